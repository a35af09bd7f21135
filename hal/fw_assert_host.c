/*
 * fw_assert_host.c: the handler of a broken firmware contract on the host
 * (firmware/fw_assert.h). Linked into build/san/libfgfw.a, the sanitizer
 * build, whose core objects are compiled with FW_ASSERT_CHECKED: it names
 * the check on stderr and aborts, so that the cmocka test or the program
 * that broke the contract fails there. Host code, beside the HAL that
 * supplies the target's handler: it uses the C library's stdio, which
 * firmware/ may not, and is never built for the target.
 */
#include <stdio.h>
#include <stdlib.h>

#include "firmware/fw_assert.h"

void fw_assert_failed(const char *file, uint32_t line)
{
    fprintf(stderr, "%s:%lu: firmware contract violated\n", file != NULL ? file : "(firmware)",
            (unsigned long)line);
    fflush(stderr);
    abort();
}
