-- A version-4 database exactly as jamsweep 433ca33 (schema 4) wrote it: one campaign, one
-- finished task, one task interrupted after 5 s (pending, with wall time), one process row
-- (sqlite3 .dump; the header pragmas follow it). tests/store/ProcessRecordTest.cpp migrates it.
PRAGMA foreign_keys=OFF;
BEGIN TRANSACTION;
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT INTO meta VALUES('schema_version','4');
INSERT INTO meta VALUES('created_at','2026-12-16T04:14:10Z');
CREATE TABLE campaigns (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    file_path TEXT NOT NULL,
    file_text TEXT NOT NULL,
    file_hash TEXT NOT NULL,
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL
);
INSERT INTO campaigns VALUES(1,'v4','v4.toml',replace('[campaign]\nname = "v4"\n[model]\nn = 256\n[run]\nequilibrate_strain = 0.1\nproduction_strain = 0.2\ncheckpoint_interval_s = 1\n[grid]\nnu = [0.62]\ngamma = [5e-2, 2e-6]\n','\n',char(10)),'c7bfc0bd495f982b','2026-12-16T04:14:10Z','2026-12-16T04:14:10Z');
CREATE TABLE tasks (
    id INTEGER PRIMARY KEY,
    key TEXT NOT NULL UNIQUE,
    hash TEXT NOT NULL UNIQUE,
    law TEXT NOT NULL,
    n INTEGER NOT NULL,
    eta REAL NOT NULL,
    dt REAL NOT NULL,
    skin REAL NOT NULL,
    equilibrate_strain REAL NOT NULL,
    production_strain REAL NOT NULL,
    nu REAL NOT NULL,
    gamma REAL NOT NULL,
    seed INTEGER NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('pending', 'running', 'done', 'failed')),
    attempts INTEGER NOT NULL DEFAULT 0,
    error TEXT,
    cost REAL NOT NULL,
    run_file TEXT NOT NULL,
    created_at TEXT NOT NULL,
    started_at TEXT,
    finished_at TEXT,
    wall_s REAL,
    host TEXT,
    code_version TEXT
, ensemble TEXT NOT NULL DEFAULT 'constant-volume'
    CHECK (ensemble IN ('constant-volume', 'constant-pressure')), pi_target REAL, barostat_strain REAL);
INSERT INTO tasks VALUES(1,'jamsweep-task-v1;law=linear;n=256;eta=1.00000000000000000e+00;dt=5.00000000000000028e-02;skin=2.00000000000000011e-01;equilibrate_strain=1.00000000000000006e-01;production_strain=2.00000000000000011e-01;sample_interval=1;nu=6.19999999999999996e-01;gamma=5.00000000000000028e-02;seed=1','0f9690495e0205ad','linear',256,1.0,0.050000000000000002775,0.2000000000000000111,0.10000000000000000555,0.2000000000000000111,0.61999999999999999555,0.050000000000000002775,1,'done',1,NULL,30720.0,'0f9690495e0205ad.h5','2026-12-16T04:14:10Z','2026-12-16T04:14:10Z','2026-12-16T04:14:11Z',0.11299224300000000609,'vm','a7fae26-dirty','constant-volume',NULL,NULL);
INSERT INTO tasks VALUES(2,'jamsweep-task-v1;law=linear;n=256;eta=1.00000000000000000e+00;dt=5.00000000000000028e-02;skin=2.00000000000000011e-01;equilibrate_strain=1.00000000000000006e-01;production_strain=2.00000000000000011e-01;sample_interval=20;nu=6.19999999999999996e-01;gamma=1.99999999999999991e-06;seed=1','9d21bafba984f3a7','linear',256,1.0,0.050000000000000002775,0.2000000000000000111,0.10000000000000000555,0.2000000000000000111,0.61999999999999999555,1.9999999999999999094e-06,1,'pending',1,NULL,768000000.0,'9d21bafba984f3a7.h5','2026-12-16T04:14:10Z','2026-12-16T04:14:11Z',NULL,5.0259711920000000873,'vm','a7fae26-dirty','constant-volume',NULL,NULL);
CREATE TABLE campaign_tasks (
    campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
    task_id INTEGER NOT NULL REFERENCES tasks(id),
    PRIMARY KEY (campaign_id, task_id)
) WITHOUT ROWID;
INSERT INTO campaign_tasks VALUES(1,1);
INSERT INTO campaign_tasks VALUES(1,2);
CREATE TABLE task_errors (
    task_id INTEGER NOT NULL REFERENCES tasks(id),
    attempt INTEGER NOT NULL,
    error TEXT NOT NULL,
    at TEXT NOT NULL
);
CREATE TABLE task_results (
    task_id INTEGER PRIMARY KEY REFERENCES tasks(id),
    sigma REAL NOT NULL,
    sigma_err REAL,
    sigma_neff REAL,
    pi REAL NOT NULL,
    pi_err REAL,
    pi_neff REAL,
    pressure REAL NOT NULL,
    pressure_err REAL,
    pressure_neff REAL,
    n1 REAL NOT NULL,
    n1_err REAL,
    n1_neff REAL,
    n2 REAL NOT NULL,
    n2_err REAL,
    n2_neff REAL,
    temperature REAL NOT NULL,
    temperature_err REAL,
    temperature_neff REAL,
    coordination REAL NOT NULL,
    coordination_err REAL,
    coordination_neff REAL,
    dissipation REAL NOT NULL,
    dissipation_err REAL,
    dissipation_neff REAL,
    elastic_energy REAL NOT NULL,
    elastic_energy_err REAL,
    elastic_energy_neff REAL,
    strain REAL NOT NULL,
    steps INTEGER NOT NULL,
    samples INTEGER NOT NULL,
    errors_converged INTEGER NOT NULL,
    inertial_number REAL,
    inertial_number_err REAL,
    friction REAL,
    friction_err REAL,
    particle_steps_per_s REAL,
    recorded_at TEXT NOT NULL
, nu REAL, nu_err REAL, nu_neff REAL);
INSERT INTO task_results VALUES(1,0.0088385360644066650326,0.00021582321002956117677,19.427821663931776896,0.016046133347418153891,0.00054973254340788166825,19.32380958645528679,0.016447136528451325454,0.00059668292183800986094,19.315145921824253605,-0.0019854911268432692134,0.00014757073810050326838,20.052686124637382647,-0.00078248158374377165501,0.00015592042178692321649,19.939821526884440316,0.00015963353265032224036,1.0582502598165210605e-05,19.29382584374832632,4.306249999999999467,0.054864646418754992041,19.395404066668472609,0.0002014236445554312715,1.4377313270197836019e-05,21.678009334859630996,0.00025085827749727907789,1.8639411168797054258e-05,19.283969975553091558,0.20000000000000003885,120,80,0,0.39471606794879637858,0.0067613880322253397045,0.55082030499446132942,0.023173589745020380104,4443017.4336367659272,'2026-12-16T04:14:11Z',NULL,NULL,NULL);
CREATE TABLE processes (
    id INTEGER PRIMARY KEY,
    host TEXT NOT NULL,
    pid INTEGER NOT NULL,
    code_version TEXT NOT NULL,
    threads INTEGER NOT NULL,
    command TEXT NOT NULL,
    started_at TEXT NOT NULL,
    last_seen_at TEXT NOT NULL,
    ended_at TEXT,
    outcome TEXT CHECK (outcome IN ('finished', 'interrupted', 'failed'))
, machine TEXT);
INSERT INTO processes VALUES(1,'vm',6101,'a7fae26-dirty',1,'jamsweep-433ca33 run v4.toml --threads 1 --order shortest-first','2026-12-16T04:14:10Z','2026-12-16T04:14:16Z','2026-12-16T04:14:16Z','interrupted','Intel(R) Xeon(R) Processor @ 2.00GHz, 2 CPUs');
CREATE INDEX tasks_status ON tasks(status);
CREATE VIEW results AS
SELECT c.name AS campaign, t.law, t.n, t.eta, t.dt, CASE WHEN t.ensemble = 'constant-pressure' THEN r.nu ELSE t.nu END AS nu, t.gamma, t.seed,
       r.sigma, r.sigma_err, r.pi, r.pi_err, r.temperature, r.temperature_err,
       r.coordination, r.coordination_err, r.strain,
       r.pressure, r.pressure_err, r.n1, r.n1_err, r.n2, r.n2_err,
       r.dissipation, r.dissipation_err, r.elastic_energy, r.elastic_energy_err,
       r.sigma_neff, r.pi_neff, r.errors_converged,
       r.inertial_number, r.inertial_number_err, r.friction, r.friction_err,
       t.equilibrate_strain, t.production_strain, t.key AS task_key, t.hash AS task_hash,
       t.ensemble, t.pi_target, r.nu_err
FROM task_results r JOIN tasks t ON t.id = r.task_id
JOIN campaign_tasks ct ON ct.task_id = t.id JOIN campaigns c ON c.id = ct.campaign_id;
COMMIT;
PRAGMA application_id = 1246581591;
PRAGMA user_version = 4;
