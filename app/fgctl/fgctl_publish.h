/*
 * fgctl_publish.h: fgctl's live view on LCM (docs/viewer.md). After every
 * control step the controller's state goes out as fgctl.state_t on
 * FGCTL_STATE_<robot> (host/control/ctl_state.h); for a robot that is not
 * the simulator's (fgctl --hal p2os|labmate ... --publish URL) also what
 * the simulator would have sent: its description on FGCTL_DESC_<robot>
 * (at start and every second) and every frame on FGCTL_FRAME_<robot>.
 * A udpm URL without a ttl gets ttl=0: the view stays on the machine
 * unless the URL says otherwise (an SSH tunnel to the viewer's port is
 * the way to watch from a laptop).
 */
#ifndef FGCTL_PUBLISH_H
#define FGCTL_PUBLISH_H

#include <stddef.h>

#include "firmware/nav/nav.h"
#include "hal/hal.h"
#include "host/rules/rb.h"

typedef struct fgctl_pub fgctl_pub;

/* Open LCM at url (NULL: LCM's default). names, when not NULL, gives the
 * rules' text (it must outlive the publisher). with_frames: publish the
 * description and the frames too. NULL with err. */
fgctl_pub *fgctl_pub_open(const char *url, const char *session, int with_frames,
                          const rb_file_t *names, char *err, size_t errlen);
/* The robot (its name makes the channels) and its goal, before the steps. */
void fgctl_pub_robot(fgctl_pub *p, const hal_robot_desc *d, double goal_x, double goal_y);
/* ctl_opts_t.on_control: one step. Publishing is best effort: a failed
 * send is counted, never stops the robot. */
void fgctl_pub_step(void *pub, const hal_frame *f, const nav_ctrl_t *c, const nav_command_t *cmd);
/* Messages that could not be sent. */
unsigned long fgctl_pub_failed(const fgctl_pub *p);
void fgctl_pub_close(fgctl_pub *p);

/* Every state published goes to sink too (a backend's --log); with url ""
 * the publisher opens no LCM and only feeds the sink. */
void fgctl_pub_sink(fgctl_pub *p, void (*sink)(void *user, const char *kind, const void *buf,
                                                int len), void *user);

/* Its LCM (tests subscribe to it over memq://; NULL with url ""). */
struct _lcm_t *fgctl_pub_lcm(fgctl_pub *p);

/* url with ttl=0 added when it is udpm:// without a ttl, into buf. */
const char *fgctl_pub_url(const char *url, char *buf, size_t len);

#endif /* FGCTL_PUBLISH_H */
