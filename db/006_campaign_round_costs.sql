-- 006_campaign_round_costs: what each round cost, kept with the round, so a
-- campaign imported from a record (rounds without runs in this database)
-- still knows and exports every round's evaluations and wall time.
ALTER TABLE campaign_rounds ADD COLUMN evaluations INTEGER;
ALTER TABLE campaign_rounds ADD COLUMN wall_s REAL;
