/*
 * fgctl_wire.h: the LCM messages decoded safely. lcm-gen 1.3's C decoder
 * trusts what it reads: a string's length is not checked for its NUL (a
 * string of length 0, or one whose last byte is not NUL, is then read past
 * its end by strlen), a negative array count makes it ask malloc for a huge
 * size, and a message cut short fails half-way with what it had allocated
 * lost (the generated subscription stub does not free it). Every receiver
 * (the server, hal/sim's client, the P2OS pose input, the viewer) decodes through
 * these instead: the bytes are walked first, against the layout of
 * lcm/<type>.lcm, and only a whole, well-formed message reaches the
 * generated decoder, which then cannot fail.
 *
 *   fgctl_cmd_t m;
 *   if (fgctl_wire_decode_cmd(rb->data, rb->data_size, &m) == 0) {
 *       ... use m ...; fgctl_cmd_t_decode_cleanup(&m);
 *   }
 *
 * Bytes after a whole message are ignored, as the generated stub ignores
 * them. Changing a .lcm file means changing its walker in fgctl_wire.c
 * (test_lcm_msg checks that each accepts what the encoder writes).
 */
#ifndef FGCTL_WIRE_H
#define FGCTL_WIRE_H

#include <stddef.h>

#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_control_t.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "lcmtypes/fgctl_hello_t.h"
#include "lcmtypes/fgctl_state_t.h"
#include "lcmtypes/fgctl_status_t.h"
#include "lcmtypes/fgctl_world_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The length of the well-formed message of the type at buf's start, or
 * -1 (a wrong type hash, a short message, a string without its NUL, a
 * negative count). */
long fgctl_wire_cmd_len(const void *buf, size_t len);
long fgctl_wire_hello_len(const void *buf, size_t len);
long fgctl_wire_desc_len(const void *buf, size_t len);
long fgctl_wire_frame_len(const void *buf, size_t len);
long fgctl_wire_world_len(const void *buf, size_t len);
long fgctl_wire_status_len(const void *buf, size_t len);
long fgctl_wire_state_len(const void *buf, size_t len);
long fgctl_wire_control_len(const void *buf, size_t len);

/* Walk, then decode into *m: 0 (free with the type's _decode_cleanup), or
 * -1 with nothing to free. */
int fgctl_wire_decode_cmd(const void *buf, size_t len, fgctl_cmd_t *m);
int fgctl_wire_decode_hello(const void *buf, size_t len, fgctl_hello_t *m);
int fgctl_wire_decode_desc(const void *buf, size_t len, fgctl_desc_t *m);
int fgctl_wire_decode_frame(const void *buf, size_t len, fgctl_frame_t *m);
int fgctl_wire_decode_world(const void *buf, size_t len, fgctl_world_t *m);
int fgctl_wire_decode_status(const void *buf, size_t len, fgctl_status_t *m);
int fgctl_wire_decode_state(const void *buf, size_t len, fgctl_state_t *m);
int fgctl_wire_decode_control(const void *buf, size_t len, fgctl_control_t *m);

#ifdef __cplusplus
}
#endif

#endif /* FGCTL_WIRE_H */
