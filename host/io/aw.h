/*
 * aw.h: the atomic writer, the one way every host program writes a file.
 *
 *   aw_t *w = aw_open("run.png", err, sizeof err);   // NULL: err says why
 *   fprintf(aw_file(w), ...);                          // write through it
 *   if (aw_commit(w, err, sizeof err) != 0) ...        // exit 3
 *
 * What aw_open decides from the path:
 *   - a regular file, or a name that does not exist yet: the data goes to a
 *     temporary file in the same directory (.NAME.tmp.XXXXXX, so globs do
 *     not pick it up) and aw_commit renames it over NAME after fflush and
 *     fsync. A reader sees the old file or the whole new one, never a part.
 *     A new file gets the mode fopen would give (0666 less the umask), a
 *     replaced one keeps its mode (and, when allowed, its owner).
 *   - "-": standard output, written in place.
 *   - a character or block device, a FIFO or a socket: written in place
 *     (renaming a file over /dev/null or a pipe would replace the node).
 *   - a symbolic link: followed to its target, which is written by the
 *     rules above; the link itself stays as it is.
 *   - a directory: refused.
 * Every write, flush, fsync, close and rename error is reported as
 * "PATH: what failed: strerror(errno)"; on any error the temporary file is
 * removed and the old file (if any) is left untouched. Programs exit 3.
 *
 * Thread-safe: writers in different threads are independent.
 */
#ifndef AW_H
#define AW_H

#include <stddef.h>
#include <stdio.h>

typedef struct aw aw_t;

/* Open path for writing. NULL with err "PATH: why" (a missing directory,
 * a directory, no permission, ...). */
aw_t *aw_open(const char *path, char *err, size_t errlen);

/* The stream to write through (buffered; do not fclose it). */
FILE *aw_file(aw_t *w);

/* The path as given to aw_open. */
const char *aw_path(const aw_t *w);

/* The errno of the first failed write so far, or 0. */
int aw_error(const aw_t *w);

/* Finish: flush, fsync and rename (regular files) or flush (in place),
 * then free w. 0, or -1 with err "PATH: what failed: why" and the
 * temporary file removed. */
int aw_commit(aw_t *w, char *err, size_t errlen);

/* Give up: the temporary file is removed, the old file left as it was;
 * w is freed. NULL is allowed. */
void aw_abort(aw_t *w);

/* The callback form: open path, emit(ctx, f), commit. emit returns 0, or
 * -1 to give up (then nothing is written: err says "PATH: cannot write
 * the output", or the write error when there was one). */
typedef int (*aw_emit_fn)(const void *ctx, FILE *f);
int aw_write(const char *path, aw_emit_fn emit, const void *ctx, char *err, size_t errlen);

#endif /* AW_H */
