-- 005_campaigns: the method's whole procedure as one resumable job. A
-- campaign runs its rounds one after another on the server: phase 1 repeats
-- independent runs until one is good quality, phase 2 (gait morphing)
-- starts each round from the previous best gait's end-of-cycle state.
-- Every round is an ordinary run; the campaign row says what comes next.
CREATE TABLE campaigns (
  id               INTEGER PRIMARY KEY,
  name             TEXT NOT NULL,
  model_hash       TEXT NOT NULL REFERENCES models(hash),  -- phase 1's model (run settings applied)
  state            TEXT NOT NULL CHECK (state IN ('running', 'paused', 'done', 'cancelled')),
  phase            INTEGER NOT NULL CHECK (phase IN (1, 2)),
  seed             INTEGER NOT NULL,
  optimiser_kind   TEXT NOT NULL,
  optimiser_params TEXT NOT NULL,                          -- every round's, as runs.ga_params
  max_tries        INTEGER NOT NULL CHECK (max_tries >= 1),
  min_rounds       INTEGER NOT NULL CHECK (min_rounds >= 0),
  max_rounds       INTEGER NOT NULL CHECK (max_rounds >= min_rounds),
  plateau          REAL NOT NULL CHECK (plateau >= 0),
  outcome          TEXT,                                   -- why it ended, in words
  created_ms       INTEGER NOT NULL,
  updated_ms       INTEGER NOT NULL
);

CREATE TABLE campaign_rounds (
  campaign      INTEGER NOT NULL REFERENCES campaigns(id),
  round         INTEGER NOT NULL,          -- 0, 1, ... over both phases
  phase         INTEGER NOT NULL CHECK (phase IN (1, 2)),
  -- The round's run; NULL for a round imported from a campaign record
  -- (strider campaign import), whose best is then given below.
  run           INTEGER UNIQUE REFERENCES runs(id),
  model_hash    TEXT NOT NULL REFERENCES models(hash),
  -- Set when the round's run is done: its best and whether it is good quality.
  best_genome       BLOB,      -- genes as IEEE-754 f64, little-endian (as individuals.genome)
  best_fitness      REAL,
  best_fell         INTEGER CHECK (best_fell IN (0, 1)),
  best_speed_m_s    REAL,
  best_distance_m   REAL,
  good_quality      INTEGER CHECK (good_quality IN (0, 1)),
  completed_ms      INTEGER,
  PRIMARY KEY (campaign, round)
) WITHOUT ROWID;
