-- World-model objects (thesis Appendix A, Table A.2; SPEC §1.9) and their change log.
-- Column names are Table A.2's in snake_case: placeX -> place_x, placeXY_var -> place_xy_var.
-- Poses are relative to the parent ("node"); world_* columns are maintained by the library
-- (resolved through the tree) so "within r of a point" queries in world coordinates are
-- index-backed: a GiST index on point(world_x, world_y) gives the candidates, z and the exact
-- sphere test filter them. Built-in types only, so any PostgreSQL works (no contrib needed).

CREATE FUNCTION wm_finite(v float8) RETURNS boolean
  LANGUAGE sql IMMUTABLE PARALLEL SAFE AS $$ SELECT abs(v) < 'Infinity'::float8 $$;

-- JPEG (FF D8 FF) or PNG (89 50 4E 47 0D 0A 1A 0A), at most 1 MiB (the library's default limit).
CREATE FUNCTION wm_picture_ok(p bytea) RETURNS boolean
  LANGUAGE sql IMMUTABLE PARALLEL SAFE AS $$
    SELECT p IS NULL OR (octet_length(p) <= 1048576 AND
      (substring(p FROM 1 FOR 3) = '\xffd8ff'::bytea OR
       substring(p FROM 1 FOR 8) = '\x89504e470d0a1a0a'::bytea)) $$;

CREATE SEQUENCE objects_id_seq START WITH 2 MINVALUE 0;

CREATE TABLE objects (
  id              bigint PRIMARY KEY DEFAULT nextval('objects_id_seq') CHECK (id >= 0),
  name            text   NOT NULL CHECK (length(name) BETWEEN 1 AND 200),
  class           text   NOT NULL DEFAULT 'object' CHECK (length(class) BETWEEN 1 AND 100),
  node            bigint REFERENCES objects (id),
  place_x         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_x)),
  place_y         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_y)),
  place_z         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_z)),
  place_a         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_a)),
  place_b         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_b)),
  place_g         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_g)),
  place_x_var     float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(place_x_var) AND place_x_var >= 0),
  place_y_var     float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(place_y_var) AND place_y_var >= 0),
  place_z_var     float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(place_z_var) AND place_z_var >= 0),
  place_a_var     float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(place_a_var) AND place_a_var >= 0),
  place_b_var     float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(place_b_var) AND place_b_var >= 0),
  place_g_var     float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(place_g_var) AND place_g_var >= 0),
  place_xy_var    float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_xy_var)),
  place_xz_var    float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_xz_var)),
  place_yz_var    float8 NOT NULL DEFAULT 0 CHECK (wm_finite(place_yz_var)),
  shape           text   NOT NULL DEFAULT 'ball'
                  CHECK (shape IN ('cube', 'box', 'ball', 'cone', 'plane', 'cylinder')),
  size            float8 NOT NULL DEFAULT 0.5 CHECK (wm_finite(size) AND size >= 0),
  size_var        float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(size_var) AND size_var >= 0),
  shape_ratio     float8 NOT NULL DEFAULT 0 CHECK (wm_finite(shape_ratio) AND shape_ratio >= 0),
  shape_ratio_var float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(shape_ratio_var) AND shape_ratio_var >= 0),
  weight          float8 CHECK (weight IS NULL OR (wm_finite(weight) AND weight >= 0)),
  weight_var      float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(weight_var) AND weight_var >= 0),
  colour          float8 NOT NULL DEFAULT 0.5 CHECK (colour BETWEEN 0 AND 1),
  colour_var      float8 NOT NULL DEFAULT 99.9 CHECK (wm_finite(colour_var) AND colour_var >= 0),
  speed_x         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(speed_x)),
  speed_y         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(speed_y)),
  speed_z         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(speed_z)),
  speed_g         float8 NOT NULL DEFAULT 0 CHECK (wm_finite(speed_g)),
  time            float8 NOT NULL CHECK (wm_finite(time)),  -- last evidence, s since 1970
  associations    text[] NOT NULL DEFAULT '{}' CHECK (cardinality(associations) <= 32),
  pic_front       bytea  CHECK (wm_picture_ok(pic_front)),
  pic_back        bytea  CHECK (wm_picture_ok(pic_back)),
  existence       float8 NOT NULL DEFAULT 0.95 CHECK (existence BETWEEN 0 AND 1),
  version         bigint NOT NULL DEFAULT 1 CHECK (version >= 1),
  -- Maintained world frame (written only by the library, see world_model.cpp).
  world_x         float8 NOT NULL DEFAULT 0,
  world_y         float8 NOT NULL DEFAULT 0,
  world_z         float8 NOT NULL DEFAULT 0,
  world_a         float8 NOT NULL DEFAULT 0,
  world_b         float8 NOT NULL DEFAULT 0,
  world_g         float8 NOT NULL DEFAULT 0,
  world_xx_var    float8 NOT NULL DEFAULT 0,
  world_yy_var    float8 NOT NULL DEFAULT 0,
  world_zz_var    float8 NOT NULL DEFAULT 0,
  world_xy_var    float8 NOT NULL DEFAULT 0,
  world_xz_var    float8 NOT NULL DEFAULT 0,
  world_yz_var    float8 NOT NULL DEFAULT 0,
  world_a_var     float8 NOT NULL DEFAULT 0,
  world_b_var     float8 NOT NULL DEFAULT 0,
  world_g_var     float8 NOT NULL DEFAULT 0,
  CHECK ((id = 0) = (node IS NULL)),  -- only the world is a root
  CHECK (node IS NULL OR node <> id)
);

CREATE INDEX objects_node ON objects (node);
CREATE INDEX objects_name ON objects (name);
CREATE INDEX objects_class ON objects (class);
CREATE INDEX objects_world_xy ON objects USING gist (point(world_x, world_y));

INSERT INTO objects (id, name, class, node, shape, size, shape_ratio, existence, time,
                     place_x_var, place_y_var, place_z_var, place_a_var, place_b_var, place_g_var)
VALUES (0, 'world', 'frame', NULL, 'plane', 0, 0, 1, 0, 0, 0, 0, 0, 0, 0),
       (1, 'robot', 'robot', 0, 'cylinder', 1.0, 0.25, 1, 0, 0, 0, 0, 0, 0, 0);

-- Change events: every committed change of an object gets the next sequence number. Writers hold
-- the world-model writer lock until commit, so numbers are gap-free and in commit order; a
-- subscriber that sees a gap has really missed something and asks for a snapshot.
CREATE TABLE wm_state (
  only_row boolean PRIMARY KEY DEFAULT true CHECK (only_row),
  seq      bigint NOT NULL DEFAULT 0
);
INSERT INTO wm_state DEFAULT VALUES;

CREATE TABLE wm_changes (
  seq       bigint PRIMARY KEY,
  object_id bigint NOT NULL,
  kind      text   NOT NULL CHECK (kind IN ('created', 'updated', 'deleted')),
  version   bigint NOT NULL,
  at        timestamptz NOT NULL DEFAULT now()
);
