<?xml version="1.0" encoding="UTF-8"?>
<!-- The office of the Rolloottori experiments (thesis §7.2, Fig. 6.9): a corridor with three rooms on
     each side (kitchen, office A, lab / meeting room, office B, office C), texturable wall segments,
     ten-plus named free locations, drinks and a stove in the kitchen, a water point in the corridor,
     a roadmap and two scripted humans. Units: metres, radians. Format: hal/sim/WORLD.md. -->
<World name="office" version="1">
  <Walls height="2.6">
    <Wall x1="0" y1="0" x2="1" y2="0"/>
    <Wall x1="5" y1="0" x2="24" y2="0"/>
    <Wall x1="24" y1="0" x2="24" y2="1"/>
    <Wall x1="24" y1="4.5" x2="24" y2="5"/>
    <Wall x1="24" y1="7" x2="24" y2="12"/>
    <Wall x1="0" y1="12" x2="2" y2="12"/>
    <Wall x1="6" y1="12" x2="24" y2="12"/>
    <Wall x1="0" y1="0" x2="0" y2="12"/>
    <Wall x1="0" y1="5" x2="3.5" y2="5"/>
    <Wall x1="4.5" y1="5" x2="5" y2="5"/>
    <Wall x1="8" y1="5" x2="11.5" y2="5"/>
    <Wall x1="12.5" y1="5" x2="13" y2="5"/>
    <Wall x1="16.5" y1="5" x2="19.5" y2="5"/>
    <Wall x1="20.5" y1="5" x2="24" y2="5"/>
    <Wall x1="0" y1="7" x2="2" y2="7"/>
    <Wall x1="3" y1="7" x2="4" y2="7"/>
    <Wall x1="7.5" y1="7" x2="13" y2="7"/>
    <Wall x1="14" y1="7" x2="15" y2="7"/>
    <Wall x1="19" y1="7" x2="20" y2="7"/>
    <Wall x1="21" y1="7" x2="24" y2="7"/>
    <Wall x1="8" y1="0" x2="8" y2="5"/>
    <Wall x1="16" y1="0" x2="16" y2="5"/>
    <Wall x1="8" y1="7" x2="8" y2="12"/>
    <Wall x1="16" y1="7" x2="16" y2="12"/>
  </Walls>
  <WallSegments>
    <WallSegment id="101" name="corridor_south_west" x1="8" y1="5" x2="5" y2="5" bottom="0.3" top="2.3" texture_seed="101"/>
    <WallSegment id="102" name="corridor_south_east" x1="16.5" y1="5" x2="13" y2="5" bottom="0.3" top="2.3" texture_seed="102"/>
    <WallSegment id="103" name="corridor_north_west" x1="4" y1="7" x2="7.5" y2="7" bottom="0.3" top="2.3" texture_seed="103"/>
    <WallSegment id="104" name="corridor_north_east" x1="15" y1="7" x2="19" y2="7" bottom="0.3" top="2.3" texture_seed="104"/>
    <WallSegment id="105" name="kitchen_south" x1="5" y1="0" x2="1" y2="0" bottom="0.2" top="2.2" texture_seed="105"/>
    <WallSegment id="106" name="lab_east" x1="24" y1="4.5" x2="24" y2="1" bottom="0.2" top="2.2" texture_seed="106"/>
    <WallSegment id="107" name="meeting_north" x1="2" y1="12" x2="6" y2="12" bottom="0.2" top="2.2" texture_seed="107"/>
    <WallSegment id="108" name="corridor_east_end" x1="24" y1="7" x2="24" y2="5" bottom="0.3" top="2.3" texture_seed="108"/>
  </WallSegments>
  <Objects>
    <Object id="201" name="kitchen_counter" class="furniture" shape="box" x="0.35" y="2.5" z="0" yaw="0" width="3" depth="0.6" height="0.9" picture_seed="201" obstacle="1"/>
    <Object id="202" name="water" class="drink" shape="cylinder" x="0.45" y="1.4" z="0.9" yaw="0" width="0.08" depth="0.08" height="0.25" picture_seed="202" obstacle="0"/>
    <Object id="203" name="coffee" class="drink" shape="cylinder" x="0.45" y="2.5" z="0.9" yaw="0" width="0.15" depth="0.15" height="0.3" picture_seed="203" obstacle="0"/>
    <Object id="204" name="tea" class="drink" shape="box" x="0.45" y="3.4" z="0.9" yaw="0" width="0.12" depth="0.08" height="0.18" picture_seed="204" obstacle="0"/>
    <Object id="205" name="stove" class="appliance" shape="box" x="7.65" y="1" z="0" yaw="3.1416" width="0.6" depth="0.6" height="0.9" picture_seed="205" obstacle="1"/>
    <Object id="206" name="water_point" class="drink" shape="cylinder" x="22" y="6.8" z="0" yaw="-1.5708" width="0.35" depth="0.35" height="1.1" picture_seed="206" obstacle="1"/>
    <Object id="207" name="meeting_table" class="furniture" shape="box" x="4" y="10" z="0" yaw="-1.5708" width="2" depth="1" height="0.75" picture_seed="207" obstacle="1"/>
    <Object id="208" name="desk_a" class="furniture" shape="box" x="12" y="0.45" z="0" yaw="1.5708" width="1.6" depth="0.8" height="0.75" picture_seed="208" obstacle="1"/>
    <Object id="209" name="desk_b" class="furniture" shape="box" x="12" y="11.55" z="0" yaw="-1.5708" width="1.6" depth="0.8" height="0.75" picture_seed="209" obstacle="1"/>
    <Object id="210" name="desk_c" class="furniture" shape="box" x="20" y="11.55" z="0" yaw="-1.5708" width="1.6" depth="0.8" height="0.75" picture_seed="210" obstacle="1"/>
    <Object id="211" name="red_box" class="object" shape="box" x="12.3" y="0.5" z="0.75" yaw="1.5708" width="0.25" depth="0.2" height="0.2" picture_seed="211" obstacle="0"/>
    <Object id="212" name="plant" class="object" shape="cylinder" x="23.5" y="11.5" z="0" yaw="3.927" width="0.5" depth="0.5" height="1.2" picture_seed="212" obstacle="1"/>
  </Objects>
  <Places>
    <Place id="401" name="home" x="1.5" y="6" theta="0"/>
    <Place id="402" name="kitchen" x="4" y="2.5" theta="-1.5708"/>
    <Place id="403" name="stove_front" x="6.6" y="1" theta="0"/>
    <Place id="404" name="kitchen_counter_front" x="1.4" y="2.5" theta="3.1416"/>
    <Place id="405" name="corridor_west" x="3" y="6" theta="0"/>
    <Place id="406" name="corridor_middle" x="10" y="6" theta="0"/>
    <Place id="407" name="corridor_east" x="18" y="6" theta="0"/>
    <Place id="408" name="water_point_front" x="22" y="5.9" theta="1.5708"/>
    <Place id="409" name="office_a" x="12" y="2.5" theta="-1.5708"/>
    <Place id="410" name="lab" x="20" y="2.5" theta="0"/>
    <Place id="411" name="lab_corner" x="22.5" y="1.2" theta="0"/>
    <Place id="412" name="meeting_room" x="4" y="8.4" theta="1.5708"/>
    <Place id="413" name="office_b" x="12" y="9.5" theta="1.5708"/>
    <Place id="414" name="office_c" x="20" y="9.5" theta="1.5708"/>
  </Places>
  <Roadmap>
    <Node id="1" x="1" y="6" name="corridor_w_end"/>
    <Node id="2" x="2.5" y="6" name="meeting_door_out"/>
    <Node id="3" x="4" y="6" name="kitchen_door_out"/>
    <Node id="4" x="8" y="6"/>
    <Node id="5" x="12" y="6" name="office_a_door_out"/>
    <Node id="6" x="13.5" y="6" name="office_b_door_out"/>
    <Node id="7" x="16" y="6"/>
    <Node id="8" x="20" y="6" name="lab_door_out"/>
    <Node id="9" x="20.5" y="6" name="office_c_door_out"/>
    <Node id="10" x="22.8" y="6" name="corridor_e_end"/>
    <Node id="11" x="4" y="4" name="kitchen_door_in"/>
    <Node id="12" x="4" y="2.5" name="kitchen"/>
    <Node id="13" x="6.5" y="2" name="stove"/>
    <Node id="14" x="2" y="1.2" name="kitchen_sw"/>
    <Node id="15" x="2" y="4" name="kitchen_nw"/>
    <Node id="16" x="12" y="4" name="office_a_door_in"/>
    <Node id="17" x="12" y="2.3" name="office_a"/>
    <Node id="18" x="10" y="2.5"/>
    <Node id="19" x="14.5" y="2.5"/>
    <Node id="20" x="20" y="4" name="lab_door_in"/>
    <Node id="21" x="20" y="2.5" name="lab"/>
    <Node id="22" x="22.5" y="1.5"/>
    <Node id="23" x="18" y="2"/>
    <Node id="24" x="2.5" y="8" name="meeting_door_in"/>
    <Node id="25" x="4" y="8.4" name="meeting"/>
    <Node id="26" x="6.5" y="9"/>
    <Node id="27" x="1.5" y="10.5"/>
    <Node id="28" x="13.5" y="8" name="office_b_door_in"/>
    <Node id="29" x="12" y="9.5" name="office_b"/>
    <Node id="30" x="10" y="9"/>
    <Node id="31" x="15" y="9.5"/>
    <Node id="32" x="20.5" y="8" name="office_c_door_in"/>
    <Node id="33" x="20" y="9.5" name="office_c"/>
    <Node id="34" x="22.5" y="9.5"/>
    <Node id="35" x="18" y="9"/>
    <Edge from="1" to="2"/>
    <Edge from="2" to="3"/>
    <Edge from="3" to="4"/>
    <Edge from="4" to="5"/>
    <Edge from="5" to="6"/>
    <Edge from="6" to="7"/>
    <Edge from="7" to="8"/>
    <Edge from="8" to="9"/>
    <Edge from="9" to="10"/>
    <Edge from="3" to="11"/>
    <Edge from="11" to="12"/>
    <Edge from="12" to="13"/>
    <Edge from="12" to="14"/>
    <Edge from="12" to="15"/>
    <Edge from="11" to="15"/>
    <Edge from="11" to="13"/>
    <Edge from="5" to="16"/>
    <Edge from="16" to="17"/>
    <Edge from="17" to="18"/>
    <Edge from="17" to="19"/>
    <Edge from="16" to="18"/>
    <Edge from="16" to="19"/>
    <Edge from="8" to="20"/>
    <Edge from="20" to="21"/>
    <Edge from="21" to="22"/>
    <Edge from="21" to="23"/>
    <Edge from="20" to="23"/>
    <Edge from="2" to="24"/>
    <Edge from="24" to="25"/>
    <Edge from="25" to="26"/>
    <Edge from="24" to="27"/>
    <Edge from="6" to="28"/>
    <Edge from="28" to="29"/>
    <Edge from="29" to="30"/>
    <Edge from="29" to="31"/>
    <Edge from="28" to="31"/>
    <Edge from="9" to="32"/>
    <Edge from="32" to="33"/>
    <Edge from="33" to="34"/>
    <Edge from="33" to="35"/>
    <Edge from="32" to="35"/>
  </Roadmap>
  <Humans>
    <Human id="301" name="alice" start="5" loop="1" leg_radius="0.06" leg_spacing="0.25" height="1.75" width="0.5" picture_seed="301">
      <Waypoint x="22.5" y="6.3" speed="1" pause="2"/>
      <Waypoint x="1.5" y="5.7" speed="1" pause="6"/>
    </Human>
    <Human id="302" name="bob" start="20" loop="1" leg_radius="0.06" leg_spacing="0.25" height="1.75" width="0.5" picture_seed="302">
      <Waypoint x="12" y="9.8" speed="0.8" pause="8"/>
      <Waypoint x="13.5" y="8" speed="0.8" pause="0"/>
      <Waypoint x="13.5" y="6.5" speed="0.8" pause="0"/>
      <Waypoint x="12" y="5.5" speed="0.8" pause="0"/>
      <Waypoint x="12" y="4" speed="0.8" pause="0"/>
      <Waypoint x="12" y="2.6" speed="0.8" pause="10"/>
      <Waypoint x="12" y="4" speed="0.8" pause="0"/>
      <Waypoint x="12" y="5.5" speed="0.8" pause="0"/>
      <Waypoint x="13.5" y="6.5" speed="0.8" pause="0"/>
      <Waypoint x="13.5" y="8" speed="0.8" pause="0"/>
    </Human>
  </Humans>
</World>
