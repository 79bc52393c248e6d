-- 011_campaign_bridge: a campaign whose tries found no good-quality gait may
-- bridge to one: up to bridge_rounds morphing rounds from the farthest try
-- that stays up at both steps (docs/campaigns.md "Bridging"). 0, the
-- default and every earlier campaign's: it ends after max_tries, as the
-- method's procedure does.
ALTER TABLE campaigns ADD COLUMN bridge_rounds INTEGER NOT NULL DEFAULT 0 CHECK (bridge_rounds BETWEEN 0 AND 1000);
