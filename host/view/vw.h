/* vw.h: ./sim view, the live browser viewer (host/view, docs/viewer.md). */
#ifndef VW_H
#define VW_H

#define VW_DEFAULT_PORT 7668 /* LCM's 7667, plus one */

int sim_cmd_view(int argc, char **argv);

#endif /* VW_H */
