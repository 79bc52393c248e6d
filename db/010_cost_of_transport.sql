-- 010_cost_of_transport: a reported metric (common/core/reported_metrics.hpp):
-- metabolic energy per kilogram of body mass and metre of forward travel
-- (J kg^-1 m^-1) over the whole run; NULL for results recorded before it.
ALTER TABLE individuals ADD COLUMN cost_of_transport_j_kg_m REAL;
