-- 008_campaign_morph_optimiser: gait-morphing rounds (phase 2) may run with
-- their own optimiser and parameters, e.g. a local search around the
-- previous round's best while phase 1's tries search the whole box. NULL
-- (both): the rounds use optimiser_kind and optimiser_params.
ALTER TABLE campaigns ADD COLUMN morph_optimiser_kind TEXT;
ALTER TABLE campaigns ADD COLUMN morph_optimiser_params TEXT;
