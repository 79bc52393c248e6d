-- 001_initial: models, clients, runs, generations, leases, individuals.
-- Times are integer milliseconds since the Unix epoch (UTC).
-- Enumerations are stored as text with CHECK constraints so that a row read
-- with the sqlite3 shell explains itself.

CREATE TABLE models (
  hash        TEXT PRIMARY KEY,        -- SHA-256 (hex) of the compiled model's XML
  name        TEXT NOT NULL,           -- species name, e.g. 'Tyrannosaurus'
  xml         TEXT NOT NULL,
  created_ms  INTEGER NOT NULL
);

CREATE TABLE clients (
  id                 INTEGER PRIMARY KEY,
  name               TEXT NOT NULL,
  build_fingerprint  TEXT NOT NULL,    -- compiler, libm, ODE version...: part of a result
  first_seen_ms      INTEGER NOT NULL,
  last_seen_ms       INTEGER NOT NULL,
  flagged            INTEGER NOT NULL DEFAULT 0 CHECK (flagged IN (0, 1)),
  flag_reason        TEXT,
  UNIQUE (name, build_fingerprint)
);

CREATE TABLE runs (
  id               INTEGER PRIMARY KEY,
  name             TEXT NOT NULL,
  model_hash       TEXT REFERENCES models(hash),   -- a species model, or
  objective        TEXT,                           -- a synthetic objective name
  state            TEXT NOT NULL CHECK (state IN ('pending', 'running', 'paused', 'done', 'cancelled')),
  seed             INTEGER NOT NULL,
  ga_params        TEXT NOT NULL,                  -- GaParams::to_text()
  optimiser_kind   TEXT NOT NULL,                  -- e.g. 'ga'
  optimiser_state  BLOB NOT NULL,                  -- saved at the start of `generation`
  generation       INTEGER NOT NULL DEFAULT 0,     -- current generation
  evaluations      INTEGER NOT NULL DEFAULT 0,     -- results recorded (kept in step with individuals)
  best_fitness     REAL,                           -- best recorded result so far
  best_generation  INTEGER,
  best_index       INTEGER,
  parent_run       INTEGER REFERENCES runs(id),    -- gait morphing: started --from this run
  created_ms       INTEGER NOT NULL,
  updated_ms       INTEGER NOT NULL,
  CHECK ((model_hash IS NULL) <> (objective IS NULL))
);
CREATE INDEX runs_by_species ON runs(model_hash, objective);

CREATE TABLE generations (
  run           INTEGER NOT NULL REFERENCES runs(id),
  idx           INTEGER NOT NULL,
  best_fitness  REAL,                 -- set when the generation completes
  mean_fitness  REAL,
  started_ms    INTEGER NOT NULL,
  completed_ms  INTEGER,
  PRIMARY KEY (run, idx)
) WITHOUT ROWID;

CREATE TABLE leases (
  id           INTEGER PRIMARY KEY,
  run          INTEGER NOT NULL REFERENCES runs(id),
  client       INTEGER NOT NULL REFERENCES clients(id),
  issued_ms    INTEGER NOT NULL,
  deadline_ms  INTEGER NOT NULL,
  state        TEXT NOT NULL CHECK (state IN ('outstanding', 'completed', 'expired'))
);
-- Only outstanding leases are ever searched; the index stays small.
CREATE INDEX leases_outstanding ON leases(run, deadline_ms) WHERE state = 'outstanding';

CREATE TABLE individuals (
  id                   INTEGER PRIMARY KEY,
  run                  INTEGER NOT NULL REFERENCES runs(id),
  generation           INTEGER NOT NULL,
  idx                  INTEGER NOT NULL,
  genome               BLOB NOT NULL,  -- genes as IEEE-754 f64, little-endian
  carried              INTEGER NOT NULL DEFAULT 0 CHECK (carried IN (0, 1)),  -- elite copied with its fitness
  status               TEXT NOT NULL DEFAULT 'pending'
                       CHECK (status IN ('pending', 'leased', 'done', 'verified', 'rejected')),
  lease                INTEGER REFERENCES leases(id),
  fitness              REAL CHECK (fitness BETWEEN -1.7976931348623157e308 AND 1.7976931348623157e308),
  fell                 INTEGER CHECK (fell IN (0, 1)),
  fall_time_s          REAL,
  distance_m           REAL,
  speed_m_s            REAL,
  cycle_time_s         REAL,
  stride_length_m      REAL,
  metabolic_energy_j   REAL,
  mechanical_energy_j  REAL,
  evaluated_by         INTEGER REFERENCES clients(id),
  verified_by          INTEGER REFERENCES clients(id),
  evaluated_ms         INTEGER,
  UNIQUE (run, generation, idx)
);
-- Best verified genome per run/species: a partial index holds only the
-- (few) verified rows, so the query is a seek whatever the table size.
CREATE INDEX individuals_verified_best ON individuals(run, fitness DESC) WHERE status = 'verified';
-- Resume: leased rows are found without scanning the table.
CREATE INDEX individuals_leased ON individuals(lease) WHERE status = 'leased';
