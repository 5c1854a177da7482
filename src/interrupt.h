/* interrupt.h — the one flag through which Ctrl-C reaches C loops.
 * The host's SIGINT handler sets it; long C computations (simulations,
 * batches, generators) poll it and return an "interrupted" status.  Never
 * longjmp out of C code; the binding turns the status into a Lua error. */
#ifndef VRSH_INTERRUPT_H
#define VRSH_INTERRUPT_H
#include <signal.h>

extern volatile sig_atomic_t vrsh_interrupt_flag;

static inline int vrsh_interrupted(void) { return vrsh_interrupt_flag != 0; }

/* Host side (main.c, l_repl.c).  vrsh_interrupt_install sets the SIGINT
 * handler: each Ctrl-C sets the flag and calls notify (which must be
 * async-signal-safe; the host uses it to set a Lua hook); Ctrl-C never ends
 * vrsh.  At a terminal, Ctrl-\ (SIGQUIT) is the hard stop: the terminal is
 * restored and vrsh dies of the signal.
 * vrsh_interrupt_clear resets the flag once an interrupt has been delivered
 * (after a top-level command, at the prompt); a Ctrl-C that arrives before
 * a command starts interrupts that command. */
void vrsh_interrupt_install(void (*notify)(void));
void vrsh_interrupt_clear(void);

#endif
