-- Objects that stopped existing (issue 14, point 6): after many misses an object's existence sits
-- at the floor; WorldModel::archive() moves such long-gone objects here, out of the queries, with
-- when and why. Same columns as objects (no constraints: a row is a record, not a live object).
CREATE TABLE objects_archive (LIKE objects INCLUDING DEFAULTS);
ALTER TABLE objects_archive ADD COLUMN archived_at timestamptz NOT NULL DEFAULT now();
CREATE INDEX objects_archive_id ON objects_archive (id);
