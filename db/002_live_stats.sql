-- 002_live_stats: what a running server reports about itself once a second,
-- so that `strider status` (another process) can show clients connected and
-- evaluation rates. Rows are overwritten in place; a stale updated_ms means
-- the server is not running.

CREATE TABLE server_heartbeat (
  id                 INTEGER PRIMARY KEY CHECK (id = 1),
  pid                INTEGER NOT NULL,
  listen             TEXT NOT NULL,     -- ADDR:PORT actually bound
  started_ms         INTEGER NOT NULL,
  updated_ms         INTEGER NOT NULL,
  clients_connected  INTEGER NOT NULL   -- authenticated connections
);

CREATE TABLE run_live_stats (
  run                 INTEGER PRIMARY KEY REFERENCES runs(id),
  evaluations_per_s   REAL NOT NULL,    -- results accepted over the last few seconds
  clients_working     INTEGER NOT NULL, -- clients holding a lease of this run
  leases_outstanding  INTEGER NOT NULL,
  updated_ms          INTEGER NOT NULL
);
