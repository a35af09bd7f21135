/* trainer_opts.c: the learners' shared command-line pieces (trainer_opts.h). */
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/hio_signal.h"
#include "host/rules/rb_util.h"
#include "host/simulator/world_gen.h"
#include "host/trainer/learn_suite.h"
#include "host/trainer/trainer_optab.h"
#include "host/trainer/trainer_opts.h"

/* The default rule file as text (build/gen/default_fcl.c, tools/embed-text). */
extern const char fgctl_default_fcl[];
extern const unsigned long fgctl_default_fcl_len;

const optab_choice_t trainer_opt_bases[] = {
    {"BG", NAV_BG}, {"BL", NAV_BL}, {"BR", NAV_BR}, {NULL, 0}};

int trainer_opt_world(const char *prog, const char *opt, const char *arg, void *vals,
                      const optab_row_t *row)
{
    uint32_t a, b;
    int fam[LEARN_SUITE_MAX_FAMILIES], n;
    if (world_gen_parse_range(arg, &a, &b) < 0) {
        return optab_bad(prog, opt, arg,
                               "a world file, a built-in name, gen-SEED, or a range gen:N "
                               "(gen-1 .. gen-N) or gen:A-B (gen-A .. gen-B, A <= B)");
    }
    if (learn_suite_parse(arg, fam, &n) < 0) {
        return optab_bad(prog, opt, arg,
                               "suite:FAMILY,... with suite families, each "
                               "once (docs/suite.md)");
    }
    memcpy((char *)vals + row->off, &arg, sizeof arg);
    return 0;
}

int trainer_opt_file(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *row)
{
    if (arg[0] == '\0') {
        return optab_bad(prog, opt, arg, "a file name");
    }
    memcpy((char *)vals + row->off, &arg, sizeof arg);
    return 0;
}

void trainer_catch_signals(void (*on)(int))
{
    hio_on_stop(on);
}

void trainer_release_signals(void)
{
    hio_on_stop(SIG_DFL);
}

const char *trainer_train_world(nav_base_t base)
{
    static const char *const train[NAV_N_BASES] = {"train-bg", "train-bl", "train-br"};
    return (unsigned)base < NAV_N_BASES ? train[base] : train[NAV_BG];
}

void trainer_inputs_init(trainer_inputs_t *in)
{
    memset(in, 0, sizeof *in);
    world_init(&in->world);
}

void trainer_inputs_free(trainer_inputs_t *in)
{
    world_free(&in->world);
    free(in->rules);
    in->rules = NULL;
}

int trainer_build_rules(const char *init, nav_base_t base, int need_block, trainer_inputs_t *in,
                        char *err, size_t errlen)
{
    rb_file_t *expert = calloc(1, sizeof *expert);
    rb_file_t *from = NULL;
    in->rules = calloc(1, sizeof *in->rules);
    char *text = NULL;
    size_t len = 0;
    int rc = -1;
    if (expert == NULL || in->rules == NULL) {
        snprintf(err, errlen, "out of memory");
        goto out;
    }
    if (rb_read_fcl_text("builtin:expert", fgctl_default_fcl, (size_t)fgctl_default_fcl_len,
                         expert, err, errlen) != 0) {
        goto out;
    }
    if (init == NULL) {
        *in->rules = *expert;
        snprintf(in->env.rules_spec, sizeof in->env.rules_spec, "builtin:expert");
        in->env.rules_hash = learn_hash(fgctl_default_fcl, (size_t)fgctl_default_fcl_len);
    } else {
        from = calloc(1, sizeof *from);
        if (from == NULL) {
            snprintf(err, errlen, "out of memory");
            goto out;
        }
        if (rb_slurp(init, &text, &len, err, errlen) != 0 ||
            rb_read_fcl_text(init, text, len, from, err, errlen) != 0) {
            goto out;
        }
        if (need_block && rb_find_block_const(from, learn_base_name(base)) == NULL) {
            snprintf(err, errlen,
                     "%s: no function block %s to start from, expected one (or --scratch to "
                     "start from random messages with this file's other blocks)",
                     init, learn_base_name(base));
            goto out;
        }
        snprintf(in->env.rules_spec, sizeof in->env.rules_spec, "%s", init);
        in->env.rules_hash = learn_hash(text, len);
        rb_file_t *o = in->rules;
        memset(o, 0, sizeof *o);
        for (int k = 0; k < NAV_N_BASES; k++) {
            const char *name = learn_base_name((nav_base_t)k);
            const rb_block_t *b = rb_find_block_const(from, name);
            o->block[o->n_blocks++] = b != NULL ? *b : *rb_find_block_const(expert, name);
        }
        for (int i = 0; i < from->n_blocks && o->n_blocks < RB_MAX_BLOCKS; i++) {
            if (learn_base_of(from->block[i].name) < 0) {
                o->block[o->n_blocks++] = from->block[i];
            }
        }
    }
    for (int i = 0; i < in->rules->n_blocks; i++) {
        rb_block_link(&in->rules->block[i]);
    }
    ctl_rules_t check;
    if (ctl_rules_from_file(in->rules, in->env.rules_spec, &check, err, errlen) != 0) {
        goto out;
    }
    in->env.rules = in->rules;
    rc = 0;
out:
    free(text);
    free(expert);
    free(from);
    return rc;
}

int trainer_load_world(const char *spec, const char *robot, trainer_inputs_t *in, char *err,
                       size_t errlen)
{
    /* gen:A-B: a generated world per episode; the first stands for them all
     * (the robot, the hash, the checks' shape) */
    uint32_t first = 0, last = 0;
    int range = world_gen_parse_range(spec, &first, &last);
    int suite = learn_suite_parse(spec, in->env.fam, &in->env.n_fam);
    in->env.gen = range == 1   ? LEARN_GEN_WORLDS
                   : suite == 1 ? LEARN_GEN_SUITE
                                : LEARN_GEN_NONE;
    in->env.gen_first = first;
    in->env.gen_last = last;
    if (range < 0 || suite < 0) { /* callers check first; a last guard */
        snprintf(err, errlen, range < 0 ? "world '%s': not a range of generated worlds; "
                 WORLD_GEN_RANGE_EXPECTED : "world '%s': not suite:FAMILY,... of "
                 "suite families", spec);
        return -1;
    }
    if (suite == 1) { /* the first family's first train world stands for them */
        if (suite_world(&in->world, in->env.fam[0], suite_seed(SUITE_TRAIN, 0), err, errlen) != 0) {
            return -1;
        }
    } else if (range == 1) {
        world_gen_def gd = world_gen_default_def();
        if (world_gen(&in->world, &gd, first, err, errlen) != 0) {
            return -1;
        }
    } else if (world_load_arg(&in->world, spec, err, errlen) != 0) {
        return -1;
    }
    if (in->world.n_robots == 0) {
        snprintf(err, errlen, "%s: no robot to learn with, expected one", spec);
        return -1;
    }
    in->env.robot = 0;
    if (robot != NULL) {
        in->env.robot = world_find_robot(&in->world, robot);
        if (in->env.robot < 0) {
            snprintf(err, errlen, "%s: no robot '%s'", spec, robot);
            return -1;
        }
    }
    char *text = world_to_string(&in->world);
    if (text == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    in->env.world_hash = learn_hash(text, strlen(text));
    free(text);
    snprintf(in->env.world_spec, sizeof in->env.world_spec, "%s", spec);
    in->env.world = &in->world;
    return 0;
}
