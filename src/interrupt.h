/* interrupt.h — the one flag through which Ctrl-C reaches C loops.
 * The host's SIGINT handler sets it; long C computations (simulations,
 * batches, generators) poll it and return an "interrupted" status.  Never
 * longjmp out of C code; the binding turns the status into a Lua error. */
#ifndef VRSH_INTERRUPT_H
#define VRSH_INTERRUPT_H
#include <signal.h>

extern volatile sig_atomic_t vrsh_interrupt_flag;

static inline int vrsh_interrupted(void) { return vrsh_interrupt_flag != 0; }

/* vrsh_interrupt_clear resets the flag once an interrupt has been delivered
 * (after a top-level command, at the prompt); a Ctrl-C that arrives before
 * a command starts interrupts that command.  The handler that sets the flag
 * is the host's (vrsh_interrupt_install, host.h). */
void vrsh_interrupt_clear(void);

#endif
