# db/: schema, migrations and the private cluster script. The world-model library applies the
# migrations; nothing to build here yet.
