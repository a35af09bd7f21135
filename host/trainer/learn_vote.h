/*
 * learn_vote.h: one rule base from several independent learning runs. For
 * every antecedent the vote takes the runs' medoid message: the message,
 * among those the runs chose, nearest all of them.
 *
 * Why: a run's rule for an antecedent it seldom met is close to a random
 * draw (docs/trainer.md, "Voting over runs"), and which antecedents those
 * are differs from run to run. A medoid keeps what most runs agree on; it
 * never averages two good choices into a bad one (HardLeft and HardRight
 * into Zero at a wall), because it only ever picks a message some run
 * chose.
 *
 *   distance(a, b) = sum over the outputs of |rank(a) - rank(b)|
 *
 * where a term's rank is its place along its variable's axis, by the
 * centre of its core ((b + c) / 2; equal centres in file order), so that
 * the order of the TERM lines in a file does not matter. The medoid has
 * the smallest sum of distances to the runs' messages; ties go to the
 * message more runs chose, then to the earliest file's.
 */
#ifndef LEARN_VOTE_H
#define LEARN_VOTE_H

#include <stddef.h>

#include "host/rules/rb.h"

#define LEARN_VOTE_MAX_FILES 256

/* Write the vote of the n files' blocks named `block` (n in
 * 1..LEARN_VOTE_MAX_FILES) into out's block of that name, which must have
 * their shape: out is typically an rb_file_copy of one of the files, or
 * one of them. Every file must have the block with the same variables
 * (names and terms) and the same antecedents in the same order, and every
 * rule must give every output a term. names[i] names files[i] in messages.
 * 0, or -1 with err ("NAME: block B: what differs, what was expected") and
 * out unchanged. */
int learn_vote_block(const rb_file_t *const *files, const char *const *names, int n,
                     const char *block, rb_file_t *out, char *err, size_t errlen);

/* How many rules of block `block` differ between a and b (-1 when either
 * lacks it or their shapes differ): the printout's "changed" count. */
int learn_vote_changed(const rb_file_t *a, const rb_file_t *b, const char *block);

#endif
