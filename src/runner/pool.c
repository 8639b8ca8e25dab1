/* pool.c: the worker pool of colony run. Workers share nothing but the
 * database; the parent only waits, forwards a stop request as SIGTERM (each
 * worker then checkpoints its job and exits), and ticks the progress line.
 * The only fork and waitpid of the program. */
#include "pool.h"
#include <errno.h>
#include <stdio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static void forward_stop(const cl_pool *p, const pid_t *kids, int n, int *forwarded)
{
    if (!*p->stop || *forwarded) return;
    for (int k = 0; k < n; k++) kill(kids[k], SIGTERM);
    *forwarded = 1;
}

static int start(const cl_pool *p, pid_t *kids)
{
    int n = p->workers > 256 ? 256 : p->workers;
    for (int k = 0; k < n; k++) {
        pid_t pid = fork();
        if (pid < 0) {
            perror("colony run: fork");
            return k;
        }
        if (pid == 0) _exit(p->work(p->ctx));
        kids[k] = pid;
    }
    return n;
}

int cl_pool_run(const cl_pool *p)
{
    pid_t kids[256];
    int n = start(p, kids), worst = 0, forwarded = 0;
    for (int done = 0; done < n;) {
        int status;
        pid_t pid = waitpid(-1, &status, p->tick ? WNOHANG : 0);
        if (pid == 0) { /* ticking: nothing exited yet */
            struct timespec second = {1, 0};
            nanosleep(&second, NULL);
            forward_stop(p, kids, n, &forwarded);
            p->tick(p->tick_ctx);
            continue;
        }
        if (pid < 0) {
            if (errno != EINTR) break;
            forward_stop(p, kids, n, &forwarded);
            continue;
        }
        done++;
        int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
        if (code > worst) worst = code;
    }
    return worst;
}
