/* stop.h: SIGINT and SIGTERM as a request to stop: the running job finishes
 * its step, checkpoints and is marked interrupted. */
#ifndef CL_STOP_H
#define CL_STOP_H
#include <signal.h>
/* Installs the handlers (once) and returns the flag they set. */
volatile sig_atomic_t *cl_stop_on_signals(void);
#endif
