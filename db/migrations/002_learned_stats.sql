-- Learned execution statistics (SPEC §1.7): an exponentially weighted mean and variance of each
-- Action definition's aPlan time and of each resource's reservation time, with the number of
-- samples. The XML time="mean, var" is the prior; these rows survive restarts.
CREATE TABLE learned_stats (
  scope      text   NOT NULL CHECK (scope IN ('action', 'resource')),
  key        text   NOT NULL CHECK (length(key) BETWEEN 1 AND 500),
  mean       float8 NOT NULL CHECK (wm_finite(mean)),
  variance   float8 NOT NULL CHECK (wm_finite(variance) AND variance >= 0),
  count      bigint NOT NULL CHECK (count >= 0),
  updated_at timestamptz NOT NULL DEFAULT now(),
  PRIMARY KEY (scope, key)
);
