-- 007_campaign_try_params: phase 1's tries may run with their own optimiser
-- parameters (a longer search, as the method's runs were, while morphing
-- rounds stay short). NULL: the tries use optimiser_params like every round.
ALTER TABLE campaigns ADD COLUMN try_optimiser_params TEXT;
