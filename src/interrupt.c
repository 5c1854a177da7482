/* interrupt.c — the Ctrl-C flag polled by C loops (see interrupt.h).  The
 * core only reads and clears it; the signal handlers that set it are the
 * host's (l_signals.c). */
#include "interrupt.h"

volatile sig_atomic_t vrsh_interrupt_flag = 0;

void vrsh_interrupt_clear(void)
{
    vrsh_interrupt_flag = 0;
}
