<?xml version="1.0" encoding="UTF-8"?>
<!-- MARY (thesis §6.1.1, Table 6.1): omni-directional mecanum base, ~0.6 m wide, ~150 kg, Panasonic
     PTU camera, Hokuyo URG-04LX at the front edge, in the Tohoku lab. Format: tasks/robots/README.md. -->
<Robot name="mary" time_scale="1.0">
  <Library actions="../actions" els="../els" tasks="../tasks" worktasks="../worktasks"/>
  <Resource name="base" aliases="PS" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Resource name="ptu" parent="base" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="worldmodel" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="listener" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="perception" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="hal" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="gateway" endpoint="http://127.0.0.1:0"/>
  <Driver name="sim">
    <Param name="world" value="../worlds/mary_lab.xml"/>
    <Param name="start" value="start"/>
    <Param name="platform" value="mary"/>
    <Param name="radius" value="0.36"/>
    <Param name="max_speed" value="0.5"/>
    <Param name="max_lateral" value="0.4"/>
    <Param name="max_omega" value="0.9"/>
    <Param name="max_accel" value="0.5"/>
    <Param name="max_alpha" value="1.5"/>
    <Param name="odo_trans_noise" value="0.03"/>
    <Param name="odo_rot_noise" value="0.05"/>
    <Param name="laser_noise" value="0.01"/>
    <Param name="laser_rate_hz" value="10"/>
    <Param name="laser_x" value="0.3"/>
    <Param name="camera_height" value="1.3"/>
    <Param name="camera_hfov_deg" value="48"/>
    <Param name="pan_rate_deg" value="60"/>
    <Param name="tilt_rate_deg" value="40"/>
    <Param name="zoom_max" value="10"/>
    <Param name="nominal_speed" value="0.4"/>
    <Param name="turn_rate" value="0.7"/>
    <Param name="step" value="0.02"/>
    <Param name="seed" value="1"/>
    <Param name="speech_dir" value="../../var/speech"/>
  </Driver>
</Robot>
