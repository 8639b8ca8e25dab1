/* colony slurm status: each job given to Slurm as Slurm sees it now, counted
 * per sweep; the states and their rules are the runner's
 * (runner/slurm_submit.h). Names, task ids and Slurm's reasons are printed
 * in their printable form (base/textsafe.h). */
#include "commands.h"
#include "../runner/slurm_submit.h"
#include "../base/textsafe.h"
#include <stdio.h>
#include <string.h>

static const char SLURM_STATUS_ABOUT[] =
    "Collects outcomes, then shows each job given to Slurm as pending, running, completed,\n"
    "failed, timed out, cancelled, interrupted or lost, with the reason Slurm gives, counted per\n"
    "sweep (--all lists every job). Slurm's state comes from sacct where accounting is\n"
    "configured, else from scontrol.";

int cmd_slurm_status(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL;
    int all = 0;
    const cli_option opts[] = {
        CLI_DB_OPTION(&dbflag),
        {"all", 0, CLI_FLAG, NULL, "list every job, not only the first 20 unfinished ones",
         .flag = &all},
        {0},
    };
    const cli_spec spec = {"colony slurm status",
                           "[SWEEP]",
                           0,
                           1,
                           SLURM_STATUS_ABOUT,
                           "colony slurm status demo --all",
                           .opts = opts,
                           .one = &sweep};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_job_list l;
    cl_error err;
    cl_error_clear(&err);
    if (cl_slurm_jobs_given(cl_db_default_path(dbflag), sweep, 1, &l, &err)) {
        cli_report(&err);
        return 1;
    }
    cl_slurm_states st = {0};
    if (cl_slurm_query_jobs(&l, &st, &err)) {
        cli_report(&err);
        cl_job_list_free(&l);
        return 1;
    }
    static const char *const STATES[] = {"pending",   "running",   "completed",   "failed",
                                         "timed out", "cancelled", "interrupted", "lost"};
    enum { NS = 8 };
    printf("%-20s %6s", "sweep", "jobs");
    for (int s = 0; s < NS; s++) printf(" %11s", STATES[s]);
    printf("\n");
    size_t first = 0;
    while (first < l.n) {
        size_t count[NS] = {0}, end = first;
        while (end < l.n && !strcmp(l.v[end].sweep, l.v[first].sweep)) {
            const char *why, *s = cl_slurm_job_state(&l.v[end], &st, &why);
            for (int k = 0; k < NS; k++) count[k] += !strcmp(s, STATES[k]);
            end++;
        }
        cl_text_shown t = {0};
        printf("%-20s %6zu", cl_text_show(&t, l.v[first].sweep), end - first);
        cl_text_shown_free(&t);
        for (int s = 0; s < NS; s++) printf(" %11zu", count[s]);
        printf("\n");
        first = end;
    }
    if (l.n == 0)
        printf("(no jobs given to Slurm%s%s)\n", sweep ? " in sweep " : "", sweep ? sweep : "");
    int shown = 0;
    for (size_t k = 0; k < l.n; k++) {
        const char *why, *s = cl_slurm_job_state(&l.v[k], &st, &why);
        if (!all && (!strcmp(s, "completed") || shown >= 20)) continue;
        if (!shown++)
            printf("\n%-16s %-12s %-14s %-11s %s\n", "job", "sweep", "slurm task", "state",
                   "reason");
        cl_text_shown t = {0};
        printf("%-16.16s %-12s %-14s %-11s %s\n", cl_text_show(&t, l.v[k].key),
               cl_text_show(&t, l.v[k].sweep), cl_text_show(&t, l.v[k].slurm_job), s,
               cl_text_show(&t, why));
        cl_text_shown_free(&t);
    }
    printf("\n(Slurm's state from %s)\n", st.source ? st.source : "scontrol");
    cl_slurm_states_free(&st);
    cl_job_list_free(&l);
    return 0;
}
