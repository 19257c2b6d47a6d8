<?xml version="1.0" encoding="UTF-8"?>
<!-- Rolloottori (thesis §6.1.2, Table 6.1): differential drive, 0.42 m wide, Sony SNC-RZ30 PTU,
     Hokuyo URG-04LX laser, in the office. One file for every service of this robot (SPEC §3);
     format: tasks/robots/README.md. Endpoints with port 0 are placeholders until the launcher
     assigns ports. -->
<Robot name="rolloottori" time_scale="1.0">
  <Library actions="../actions" els="../els" tasks="../tasks" worktasks="../worktasks"/>
  <Resource name="base" aliases="PS" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Resource name="ptu" parent="base" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="worldmodel" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="listener" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="perception" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="hal" endpoint="tcp://127.0.0.1:0" events="tcp://127.0.0.1:0"/>
  <Service name="gateway" endpoint="http://127.0.0.1:0"/>
  <Driver name="sim">
    <Param name="world" value="../worlds/office.xml"/>
    <Param name="start" value="home"/>
    <Param name="platform" value="rolloottori"/>
    <Param name="radius" value="0.23"/>
    <Param name="max_speed" value="0.45"/>
    <Param name="max_omega" value="1.2"/>
    <Param name="max_accel" value="0.8"/>
    <Param name="max_alpha" value="3.0"/>
    <Param name="odo_trans_noise" value="0.02"/>
    <Param name="odo_rot_noise" value="0.03"/>
    <Param name="loc_sigma_xy" value="0.03"/>
    <Param name="loc_sigma_theta" value="0.02"/>
    <Param name="laser_noise" value="0.01"/>
    <Param name="laser_rate_hz" value="10"/>
    <Param name="laser_x" value="0.15"/>
    <Param name="camera_height" value="0.85"/>
    <Param name="camera_hfov_deg" value="45"/>
    <Param name="pan_rate_deg" value="100"/>
    <Param name="tilt_rate_deg" value="70"/>
    <Param name="zoom_max" value="25"/>
    <Param name="nominal_speed" value="0.4"/>
    <Param name="turn_rate" value="0.8"/>
    <Param name="step" value="0.02"/>
    <Param name="seed" value="1"/>
    <Param name="speech_dir" value="../../var/speech"/>
  </Driver>
</Robot>
