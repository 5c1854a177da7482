/* l_signals.c — the host's signal handlers: SIGINT sets the flag the core
 * polls (interrupt.h) and calls the host's notify; Ctrl-\ (SIGQUIT) is the
 * hard stop, which restores the terminal before vrsh dies of the signal.
 * Everything the handlers touch is async-signal-safe: the flag, tcsetattr,
 * sigaction, raise. */
#include "host.h"
#include "interrupt.h"
#include <signal.h>
#include <stddef.h>
#include <termios.h>
#include <unistd.h>

static void (*notify_fn)(void);
static struct termios saved_tty;         /* terminal modes at start-up */
static int have_tty;

static void on_sigint(int sig)
{
    (void)sig;
    vrsh_interrupt_flag = 1;
    if (notify_fn) notify_fn();
}

/* Ctrl-\: leave the terminal as it was found (readline may have it in raw
 * mode), then die of SIGQUIT as if there were no handler */
static void on_sigquit(int sig)
{
    struct sigaction dfl;
    if (have_tty) tcsetattr(STDIN_FILENO, TCSANOW, &saved_tty);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    dfl.sa_flags = 0;
    sigaction(sig, &dfl, NULL);
    raise(sig);
}

void vrsh_interrupt_install(void (*notify)(void))
{
    struct sigaction sa;
    notify_fn = notify;
    if (isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &saved_tty) == 0) have_tty = 1;
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;              /* no SA_RESTART: a blocked read returns EINTR */
    sigaction(SIGINT, &sa, NULL);
    if (have_tty) {
        sa.sa_handler = on_sigquit;
        sigaction(SIGQUIT, &sa, NULL);
    }
}
