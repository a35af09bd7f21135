/* aw_i.h: inside the atomic writer (host/io/aw.c, aw_path.c). */
#ifndef AW_I_H
#define AW_I_H

#include <stddef.h>

/* Length of path's directory part with its trailing '/' (0: no '/'). */
size_t aw_dir_len(const char *path);

/* path with every symbolic link along the final name followed (the
 * directories on the way are left to the kernel): a heap string, which
 * may name a file that does not exist yet (a dangling link's target).
 * NULL with *e set (ELOOP, ENOMEM, readlink's errno). */
char *aw_follow(const char *path, int *e);

/* Create a new temporary file beside target (.NAME.tmp.XXXXXX) with mode
 * 0666 less the umask, as fopen would. The descriptor, with *tmp its heap
 * name; -1 with errno set. */
int aw_make_temp(const char *target, char **tmp);

#endif /* AW_I_H */
