-- 003_lease_items: the individuals each lease holds, one row per lease (the
-- indices packed as little-endian u32), so issuing a lease is one INSERT
-- instead of an UPDATE per individual, and a restarted server can re-create
-- the leases that were outstanding when it died (their clients' late
-- results are then still accepted). Lease ids are chosen by the server
-- (run << 40 | counter, docs/server.md), not by SQLite.

CREATE TABLE lease_items (
  lease       INTEGER PRIMARY KEY REFERENCES leases(id),
  generation  INTEGER NOT NULL,
  indices     BLOB NOT NULL
);
