-- 009_spot_checks: spot checks against lying clients (docs/server.md
-- "Verification").
-- spot_check_fraction: the share of a trusted client's results that another
-- client re-evaluates (new or disputed clients: every result). 0 disables.
ALTER TABLE runs ADD COLUMN spot_check_fraction REAL NOT NULL DEFAULT 0.03
  CHECK (spot_check_fraction >= 0 AND spot_check_fraction <= 1);
-- A campaign's rounds are runs created with its fraction.
ALTER TABLE campaigns ADD COLUMN spot_check_fraction REAL NOT NULL DEFAULT 0.03
  CHECK (spot_check_fraction >= 0 AND spot_check_fraction <= 1);
-- The optimiser state at the start of every generation, so that a run can
-- be rewound to the earliest generation holding a caught liar's unchecked
-- results. optimiser_states keeps the current one (read on every resume).
CREATE TABLE generation_states (
  run         INTEGER NOT NULL REFERENCES runs(id),
  generation  INTEGER NOT NULL,
  state       BLOB NOT NULL,
  PRIMARY KEY (run, generation)
);  -- a rowid table: its rows are large blobs
-- Runs created before this migration can be rewound to their current
-- generation only.
INSERT INTO generation_states (run, generation, state)
  SELECT r.id, r.generation, o.state FROM runs r JOIN optimiser_states o ON o.run = r.id;
