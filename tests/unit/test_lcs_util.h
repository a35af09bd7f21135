/* test_lcs_util.h: helpers shared by the classifier system's cmocka tests
 * (tests/unit/test_lcs_*.c); includes test_util.h (cmocka). */
#ifndef TEST_LCS_UTIL_H
#define TEST_LCS_UTIL_H

#include <string.h>

#include "test_util.h"

#include "firmware/fuzzy/fz.h"

/* An engine of any shape and no rules: input i has tin[i] triangle terms
 * centred on 0..tin[i]-1 over [-1, tin[i]], output o tout[o] of them; the
 * engine's variables point into the struct, so keep it in place. */
typedef struct {
    fz_term_t t[FZ_MAX_INPUTS + FZ_MAX_OUTPUTS][FZ_MAX_TERMS];
    fz_var_t in[FZ_MAX_INPUTS], out[FZ_MAX_OUTPUTS];
    fz_engine_t e;
} shape_t;

static inline void shape_make(shape_t *s, int n_in, const int *tin, int n_out, const int *tout)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < n_in + n_out; i++) {
        int n = i < n_in ? tin[i] : tout[i - n_in];
        for (int k = 0; k < n; k++) {
            fx_q16_t c = FX_Q16_INT(k);
            assert_int_equal(fz_term_init(&s->t[i][k], c - FX_Q16_ONE, c, c, c + FX_Q16_ONE, 0), FZ_OK);
        }
        fz_var_t v = {-FX_Q16_ONE, FX_Q16_INT(n), 0, (uint8_t)n, s->t[i]};
        if (i < n_in) {
            s->in[i] = v;
        } else {
            s->out[i - n_in] = v;
        }
    }
    s->e = (fz_engine_t){(uint8_t)n_in, (uint8_t)n_out, 0, s->in, s->out, NULL, NULL, NULL, NULL, 0, 0};
}

#endif
