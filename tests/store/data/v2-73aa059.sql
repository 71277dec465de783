-- A version-2 database exactly as jamsweep 73aa059 (schema 2) wrote it: one campaign, one
-- finished task (sqlite3 .dump; the header pragmas follow it). tests/store/ProcessRecordTest.cpp
-- migrates it.
PRAGMA foreign_keys=OFF;
BEGIN TRANSACTION;
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT INTO meta VALUES('schema_version','2');
INSERT INTO meta VALUES('created_at','2026-12-14T05:10:45Z');
CREATE TABLE campaigns (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    file_path TEXT NOT NULL,
    file_text TEXT NOT NULL,
    file_hash TEXT NOT NULL,
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL
);
INSERT INTO campaigns VALUES(1,'v2','v2.toml',replace('[campaign]\nname = "v2"\n[model]\nn = 256\n[run]\nequilibrate_strain = 0.2\nproduction_strain = 0.6\n[grid]\nnu = [0.6]\ngamma = [5e-2]\n','\n',char(10)),'342c7e30ed3114b4','2026-12-14T05:10:45Z','2026-12-14T05:10:45Z');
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
INSERT INTO tasks VALUES(1,'jamsweep-task-v1;law=linear;n=256;eta=1.00000000000000000e+00;dt=5.00000000000000028e-02;skin=2.00000000000000011e-01;equilibrate_strain=2.00000000000000011e-01;production_strain=5.99999999999999978e-01;sample_interval=1;nu=5.99999999999999978e-01;gamma=5.00000000000000028e-02;seed=1','fec086593820ebba','linear',256,1.0,0.050000000000000002775,0.2000000000000000111,0.2000000000000000111,0.59999999999999997779,0.59999999999999997779,0.050000000000000002775,1,'done',1,NULL,81920.0,'fec086593820ebba.h5','2026-12-14T05:10:45Z','2026-12-14T05:10:45Z','2026-12-14T05:10:45Z',0.077174268000000004197,'vm','before-points-17-g73aa059','constant-volume',NULL,NULL);
CREATE TABLE campaign_tasks (
    campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
    task_id INTEGER NOT NULL REFERENCES tasks(id),
    PRIMARY KEY (campaign_id, task_id)
) WITHOUT ROWID;
INSERT INTO campaign_tasks VALUES(1,1);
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
INSERT INTO task_results VALUES(1,0.0081921741163113164646,6.7760327858068291955e-05,34.144119335345315846,0.01784401346698291646,0.00029835116139672446635,29.70243889135467441,0.018636600106989437836,0.00036390552910657922172,29.343413936743800718,-0.0024164215242009103035,0.00017343891358838207147,31.477920462674834566,-3.86616041813146532e-05,0.00027231151282239638008,29.931716253231158476,0.00029882910183838827565,1.0566196724166348932e-05,29.215053409231128256,4.490690104166665364,0.033763006028467504315,29.540885074487636785,0.0003288244773049596838,1.5845525988284535297e-05,34.021446713384321468,0.00040780780960271569924,1.5176973775115894403e-05,29.178269026377599004,0.60000000000000008881,320,240,0,0.37430336647783979397,0.0031291683429291090347,0.45909930136902421526,0.008564044492545126036,6600245.7850316381083,'2026-12-14T05:10:45Z',NULL,NULL,NULL);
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
PRAGMA user_version = 2;
