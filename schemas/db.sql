-- colony's job database (SQLite). Version 9 (version 1 lacked the summaries'
-- guard columns, version 2 the jobs' Slurm columns, version 3 the three rho_dot/rho
-- columns, version 4 had slice_stats with a rowid, version 5 lacked the summaries'
-- cost columns, version 6 stored absolute paths and had no identity, version 7 had
-- no sweep_jobs: a job was in one sweep only, version 8 had no precision targets
-- and cost models; src/jobdb/db.c migrates them,
-- src/jobdb/db_paths.c the paths).
-- This file is compiled into the program (src/jobdb/db.c applies it to a new
-- database and records PRAGMA user_version = 9); a database of a newer
-- version is refused. Queries in the README rely on the jobs table's
-- columns key, sweep, status, params, digest and error.

CREATE TABLE identity (                 -- one row: the database's id, also in runs/.colony-db
    id          TEXT NOT NULL           -- 32 hex digits, random, made with the database
);
INSERT INTO identity VALUES (lower(hex(randomblob(16))));

CREATE TABLE sweeps (
    name        TEXT PRIMARY KEY,
    file        TEXT NOT NULL,          -- the sweep file it was submitted from
    ckpt_every_steps INTEGER NOT NULL,  -- checkpoint every this many steps
    ckpt_every_seconds REAL NOT NULL,   -- or this many wall-clock seconds, whichever comes first
    created     TEXT NOT NULL           -- UTC, ISO 8601
);

CREATE TABLE jobs (
    id          INTEGER PRIMARY KEY,
    key         TEXT NOT NULL UNIQUE,   -- SHA-256 of the canonical scene JSON
    sweep       TEXT NOT NULL REFERENCES sweeps(name), -- the sweep that first submitted it;
                                        -- every sweep it is in: sweep_jobs
    status      TEXT NOT NULL DEFAULT 'pending'
                CHECK (status IN ('pending', 'running', 'interrupted', 'done', 'failed')),
    params      TEXT NOT NULL,          -- canonical JSON of the swept parameters (path -> value)
    grp         TEXT NOT NULL,          -- canonical JSON of the swept parameters less the seed
    seed        INTEGER NOT NULL,
    scene       TEXT NOT NULL,          -- canonical JSON of the whole decoded scene
    attempts    INTEGER NOT NULL DEFAULT 0,
    lease_owner TEXT,                   -- host:pid of the worker running it
    lease_expires REAL,                 -- unix time
    step        INTEGER,                -- progress
    sim_time    REAL,                   -- h
    coverage    REAL,
    cells       INTEGER,
    wall_s      REAL,                   -- wall time spent on the job, all attempts
    dir         TEXT NOT NULL,          -- the job's directory (checkpoints, result): runs/<key, 16
                                        -- digits>, relative to the database's folder
    checkpoint  TEXT,                   -- the last good checkpoint: dir/checkpoint.h5
    checkpoint_sha256 TEXT,
    checkpoint_prev_sha256 TEXT,        -- of the one before, kept beside it
    result      TEXT,                   -- dir/result.h5 when done
    digest      TEXT,                   -- SHA-256 of the final state
    error       TEXT,                   -- why it failed (or was interrupted)
    code_version TEXT,
    created     TEXT NOT NULL,
    started     TEXT,
    finished    TEXT,
    updated     TEXT,
    slurm_job   TEXT,                   -- colony slurm: the array task (ARRAY_INDEX) last given this job
    outcome_sha256 TEXT                 -- colony collect: checksum of the outcome file last imported
);
CREATE INDEX jobs_claim ON jobs(status, id);
CREATE INDEX jobs_sweep ON jobs(sweep, grp);

CREATE TABLE sweep_jobs (               -- each sweep's jobs: a job (one scene, one key) is in
    sweep       TEXT NOT NULL REFERENCES sweeps(name), -- every sweep that submitted it, and
    job         INTEGER NOT NULL REFERENCES jobs(id),  -- runs once for all of them
    params      TEXT NOT NULL,          -- its swept parameters in this sweep (canonical JSON)
    grp         TEXT NOT NULL,          -- the same less the seed: its group in this sweep
    PRIMARY KEY (sweep, job)
) WITHOUT ROWID;
CREATE INDEX sweep_jobs_grp ON sweep_jobs(sweep, grp); -- a sweep's jobs in the order of its groups

CREATE TABLE events (
    id          INTEGER PRIMARY KEY,
    job         INTEGER REFERENCES jobs(id),
    time        TEXT NOT NULL,
    kind        TEXT NOT NULL,          -- submitted, claimed, checkpoint, resumed, interrupted, done, failed, ...
    message     TEXT
);
CREATE INDEX events_job ON events(job);

CREATE TABLE summaries (                -- per-job derived quantities
    job         INTEGER PRIMARY KEY REFERENCES jobs(id),
    k_g         REAL,                   -- 1/h, fitted from ln N(t)
    rho_rate    REAL,                   -- rho_dot/rho, 1/h
    gamma       REAL,
    density_strain REAL,
    k_g_paper   REAL,
    k_g_euler_lotka REAL,
    cells       INTEGER,
    sim_time    REAL,
    steps       INTEGER,
    wall_s      REAL,
    stability   REAL,                   -- guards: largest dt * contact relaxation rate (unstable past 2)
    max_overlap REAL,                   -- um, the largest overlap seen
    dt_min      REAL,                   -- h, the smallest and largest step taken
    dt_max      REAL,
    rejected    INTEGER,                -- adaptive: steps repeated at a smaller dt
    rho_rate_bulk REAL,                 -- 1/h, rho_dot/rho three ways (docs/model.md): bulk compression (= rho_rate),
    rho_rate_paper REAL,                -- the paper's top-half fit over coverages 0.2-1.0,
    rho_rate_flux REAL,                 -- the top half's area budget from the velocities (sphere; else NULL)
    cell_steps  INTEGER,                -- what the attempt that finished the job cost: cells x steps it took,
    attempt_s   REAL,                   -- s, its wall time,
    peak_memory_mib REAL,               -- MiB, its peak resident memory (NULL: not measured)
    defect_check_failed INTEGER         -- analysed frames whose defects failed their topological check (NULL: defects not analysed)
);

CREATE TABLE slice_stats (              -- per job, frame, slice and observable: the slice mean
    job         INTEGER NOT NULL REFERENCES jobs(id),
    frame       INTEGER NOT NULL,
    target      REAL NOT NULL,          -- the frame's target coverage (or time)
    slice       INTEGER NOT NULL,
    coord       REAL NOT NULL,          -- theta (rad), r or x (um)
    observable  TEXT NOT NULL,
    n           REAL NOT NULL,          -- cells in the slice
    value       REAL NOT NULL,
    PRIMARY KEY (job, frame, slice, observable)
) WITHOUT ROWID;                        -- one B-tree: the rows live in their primary key's

CREATE TABLE ensembles (                -- colony aggregate: over the seeds of a group
    sweep       TEXT NOT NULL,
    grp         TEXT NOT NULL,
    target      REAL NOT NULL,
    slice       INTEGER NOT NULL,
    coord       REAL NOT NULL,
    observable  TEXT NOT NULL,
    seeds       INTEGER NOT NULL,       -- jobs (seeds) that contributed
    mean        REAL NOT NULL,
    std         REAL NOT NULL,
    sem         REAL NOT NULL,
    PRIMARY KEY (sweep, grp, target, slice, observable)
);

CREATE TABLE precision_groups (         -- a sweep's precision targets: one per group of a sweep
    sweep       TEXT NOT NULL REFERENCES sweeps(name), -- that asked for an error bar in place
    grp         TEXT NOT NULL,          -- of a seed range (docs/sweeps.md)
    target      TEXT NOT NULL,          -- canonical JSON: observables, frame, slices, error, seeds
    first_seed  INTEGER NOT NULL,       -- the group's seeds are first_seed, first_seed + 1, ...
    pilot       INTEGER NOT NULL,       -- seeds run before the decision
    max_seeds   INTEGER NOT NULL,       -- the most seeds the group may take
    seeds       INTEGER,                -- NULL until the pilot is done: the seeds it takes
    decided     TEXT,                   -- UTC, when seeds was decided
    reason      TEXT,                   -- how: the slice that set it, or why it stops at the maximum
    PRIMARY KEY (sweep, grp)
) WITHOUT ROWID;

CREATE TABLE precision_seeds (          -- a precision group's seeds beyond its pilot, held until
    sweep       TEXT NOT NULL,          -- the pilot decides how many of them become jobs
    grp         TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    key         TEXT NOT NULL,          -- as jobs.key, params, scene
    params      TEXT NOT NULL,
    scene       TEXT NOT NULL,
    PRIMARY KEY (sweep, grp, seed),
    FOREIGN KEY (sweep, grp) REFERENCES precision_groups(sweep, grp)
) WITHOUT ROWID;

CREATE TABLE cost_models (              -- what a cell-step costs on a machine: colony calibrate,
    id          INTEGER PRIMARY KEY,    -- or fitted on the finished jobs
    host        TEXT NOT NULL,          -- the host it was measured on
    cpu         TEXT NOT NULL,          -- its processor's model name
    created     TEXT NOT NULL,          -- UTC, ISO 8601
    source      TEXT NOT NULL,          -- 'calibrate' or 'jobs'
    model       TEXT NOT NULL           -- canonical JSON of the fitted parameters
);
