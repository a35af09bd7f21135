# mk/io.mk: the tests of host/io, the atomic writer and the number parser
# (the library itself, build/{host,san}/libaw.a, is in the top Makefile:
# every fragment links it).
#
#   build/tests/test_aw       regular files, FIFOs, devices, "-", links (cmocka)
#   build/tests/test_num      the number parser: whole strings, ranges, messages
#   tests/e2e/atomic_write.sh ./sim png -o /dev/full exits 3 and leaves the
#                             device; --write-world, fclc and fgctl --log
#                             through links, FIFOs, - and full devices

$(BUILD)/tests/test_aw: $(BUILD)/san/tests/unit/test_aw.o $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka
$(BUILD)/tests/test_num: $(BUILD)/san/tests/unit/test_num.o $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka
TESTS += $(BUILD)/tests/test_aw $(BUILD)/tests/test_num tests/e2e/atomic_write.sh
# (fclc by path: mk/rules.mk is read after this file.)
tests/e2e/atomic_write.sh: $(BUILD)/tools/fclc
