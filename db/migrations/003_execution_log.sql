-- Append-only execution log (SPEC §7): what each resource's Action pool did, when. Rows are
-- never changed or removed; the triggers refuse UPDATE, DELETE and TRUNCATE.
CREATE TABLE execution_log (
  id        bigserial PRIMARY KEY,
  time      float8 NOT NULL CHECK (wm_finite(time)),  -- robot time [s] from the Clock
  logged_at timestamptz NOT NULL DEFAULT now(),
  resource  text   NOT NULL,
  task_id   bigint,
  action_id bigint,
  event     text   NOT NULL CHECK (length(event) BETWEEN 1 AND 200),
  detail    jsonb  NOT NULL DEFAULT '{}'
);
CREATE INDEX execution_log_resource_time ON execution_log (resource, time);
CREATE INDEX execution_log_task ON execution_log (task_id);

CREATE FUNCTION execution_log_append_only() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  RAISE EXCEPTION 'execution_log is append-only: % refused', TG_OP
    USING ERRCODE = 'insufficient_privilege';
END $$;

CREATE TRIGGER execution_log_no_change BEFORE UPDATE OR DELETE ON execution_log
  FOR EACH ROW EXECUTE FUNCTION execution_log_append_only();
CREATE TRIGGER execution_log_no_truncate BEFORE TRUNCATE ON execution_log
  FOR EACH STATEMENT EXECUTE FUNCTION execution_log_append_only();
