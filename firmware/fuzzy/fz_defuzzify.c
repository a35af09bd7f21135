/*
 * fz_defuzzify.c: which defuzzifier an output takes, the chain's closed
 * forms (fz_defuzz_chain.c) or the general sweep (fz_defuzz.c).
 *
 * Built with FZ_CHAIN_ONLY (the controller images of make firmware,
 * mk/firmware.mk) this unit knows the chains alone, so that the sweep and
 * its 64-bit helpers stay out of the 8 KiB image: fz_defuzz_supported then
 * refuses an engine with any other output, which nav_init reports as
 * NAV_ERR_DEFUZZ. The host, the classifier-system image and the golden
 * runner take every output.
 */
#include "fz_cog.h"
#include "../fw_assert.h"

int fz_defuzz_supported(const fz_engine_t *e)
{
#if defined(FZ_CHAIN_ONLY)
    uint32_t all = (1u << e->n_outputs) - 1u;
    return (e->chain_outputs & all) == all;
#else
    (void)e;
    return 1;
#endif
}

int fz_defuzzify(const fz_engine_t *e, fz_work_t *w, uint8_t o, fx_q16_t *out)
{
    FW_REQUIRE(e != NULL && w != NULL && out != NULL);
    FW_REQUIRE(o < e->n_outputs && e->n_outputs <= FZ_MAX_OUTPUTS);
    const fz_var_t *v = &e->outputs[o];
    FW_REQUIRE(v->n_terms <= FZ_MAX_TERMS && (v->terms != NULL || v->n_terms == 0u));
    if ((e->chain_outputs & (1u << o)) != 0u) {
        return fz_cog_chain(v, w->act[o], out);
    }
#if defined(FZ_CHAIN_ONLY)
    /* An engine fz_defuzz_supported refuses: its caller broke the contract.
     * The release build answers as for an empty set. */
    FW_REQUIRE(0);
    *out = v->default_value;
    return 0;
#else
    return fz_cog_sweep(v, w->act[o], w, out);
#endif
}
