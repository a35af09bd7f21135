/* p2os_eng_i.h: what the P2OS engine's three files share; not for other
 * users. p2os_eng_input.c calls p2os_eng_open.c (opening) and
 * p2os_eng_run.c (the running link); p2os_eng_run.c calls
 * p2os_eng_open.c; p2os_eng_open.c calls neither. */
#ifndef P2OS_ENG_I_H
#define P2OS_ENG_I_H

#include "hal/p2os/p2os_engine.h"

/* ---- p2os_eng_open.c: helpers ---- */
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

/* ---- p2os_eng_open.c: the opening states' handlers ---- */
/* eng_ask, and the state becomes P2OS_ST_LINKING. */
void eng_ask_link(p2os_engine *e, p2os_op_kind kind, long baud);
/* The open ends with rc (the link closed, P2OS_EV_OPEN_FAILED). */
void eng_open_failed(p2os_engine *e, int rc);
/* The driver's answer to the op `was` while opening (p2os_eng_linked). */
void eng_open_linked(p2os_engine *e, double now, int was, int ok, p2os_link_kind kind,
                     int transient, const char *why);
void eng_link_failed_opening(p2os_engine *e, double now, const char *why);
void eng_sync_packet(p2os_engine *e, const p2os_packet *p, double now);
void eng_sync_deadline(p2os_engine *e, double now);
void eng_wait_sip_packet(p2os_engine *e, const p2os_packet *p, double now);
void eng_wait_sip_poll(p2os_engine *e, double now);

/* ---- p2os_eng_run.c: the connected states' handlers ---- */
void eng_running_packet(p2os_engine *e, const p2os_packet *p, double now);
void eng_lost_packet(p2os_engine *e, const p2os_packet *p, double now);
void eng_lost_linked(p2os_engine *e, double now, int ok, const char *why);
void eng_link_down(p2os_engine *e, double now, const char *why);
void eng_service(p2os_engine *e, double now);
double eng_service_wake(const p2os_engine *e);

#endif /* P2OS_ENG_I_H */
