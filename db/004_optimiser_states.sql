-- 004_optimiser_states: the optimiser state (about 0.5 MB at population 1000)
-- moves out of the runs row. The runs row's counters change with every
-- result batch, and SQLite rewrites a whole row, overflow pages included, on
-- every UPDATE: with the state inside, each batch copied half a megabyte.
CREATE TABLE optimiser_states (
  run    INTEGER PRIMARY KEY REFERENCES runs(id),
  state  BLOB NOT NULL   -- saved at the start of runs.generation
);
INSERT INTO optimiser_states (run, state) SELECT id, optimiser_state FROM runs;
ALTER TABLE runs DROP COLUMN optimiser_state;
