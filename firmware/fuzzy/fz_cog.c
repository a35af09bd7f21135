/* fz_cog.c: built for size (-Os), the one out-of-line copy of fz_cog.h's
 * fz_cog_u, fz_cog_begin, fz_edge_at and fz_cog_end; on the host they are
 * inline and this file is empty. */
#define FZ_COG_DEFINE
#include "fz_cog.h"

#if !defined(__OPTIMIZE_SIZE__)
typedef int fz_cog_empty_unit; /* ISO C wants something in a file */
#endif
