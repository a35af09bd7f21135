# mk/io.mk: the atomic writer's tests (the library itself, host/io as
# build/{host,san}/libaw.a, is in the top Makefile: every fragment links it).
#
#   build/tests/test_aw       regular files, FIFOs, devices, "-", links (cmocka)
#   tests/e2e/atomic_write.sh ./sim png -o /dev/full exits 3 and leaves the
#                             device; --write-world, fclc and fgctl --log
#                             through links, FIFOs, - and full devices

$(BUILD)/tests/test_aw: $(BUILD)/san/tests/unit/test_aw.o $(AW_SAN_LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) -o $@ $^ -lcmocka
TESTS += $(BUILD)/tests/test_aw tests/e2e/atomic_write.sh
# (fclc by path: mk/rules.mk is read after this file.)
tests/e2e/atomic_write.sh: $(BUILD)/tools/fclc
