/* p2os_eng_i.h: what p2os_engine.c (opening) and p2os_eng_run.c (the
 * running link) share; not for other users. */
#ifndef P2OS_ENG_I_H
#define P2OS_ENG_I_H

#include "hal/p2os/p2os_engine.h"

void eng_fail(p2os_engine *e, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void eng_event(p2os_engine *e, p2os_event ev);
/* Queue a command packet: 0, or -1 when the link is not open. */
int eng_cmd(p2os_engine *e, uint8_t cmd, double now);
int eng_cmd_int(p2os_engine *e, uint8_t cmd, int32_t v, double now);
/* Ask the driver for P2OS_OP_OPEN or P2OS_OP_RATE (the state stays). */
void eng_ask(p2os_engine *e, p2os_op_kind kind, long baud);
void eng_close_link(p2os_engine *e);
int eng_start_server(p2os_engine *e, double now);
void eng_take_names(p2os_engine *e, const p2os_packet *p);

void eng_take_sip(p2os_engine *e, const p2os_packet *p, double now);
void eng_running_packet(p2os_engine *e, const p2os_packet *p, double now);
void eng_lost_packet(p2os_engine *e, const p2os_packet *p, double now);
void eng_lost_linked(p2os_engine *e, double now, int ok, const char *why);
void eng_link_down(p2os_engine *e, double now, const char *why);
void eng_service(p2os_engine *e, double now);
double eng_service_wake(const p2os_engine *e);

#endif /* P2OS_ENG_I_H */
