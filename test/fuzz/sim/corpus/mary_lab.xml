<?xml version="1.0" encoding="UTF-8"?>
<!-- The MARY laboratory (thesis §7.1, Figs. 7.3 and 7.5): one 8 m x 6 m room with three texturable wall
     segments, a table, a shelf with the object to search for, free locations, a roadmap and a human who
     crosses the room (the pose reservation experiment's "human occluding the planned path").
     Units: metres, radians. Format: hal/sim/WORLD.md. -->
<World name="mary_lab" version="1">
  <Walls height="2.6">
    <Wall x1="0" y1="0" x2="3" y2="0"/>
    <Wall x1="7" y1="0" x2="8" y2="0"/>
    <Wall x1="8" y1="0" x2="8" y2="1"/>
    <Wall x1="8" y1="4" x2="8" y2="6"/>
    <Wall x1="8" y1="6" x2="5" y2="6"/>
    <Wall x1="1" y1="6" x2="0" y2="6"/>
    <Wall x1="0" y1="6" x2="0" y2="0"/>
  </Walls>
  <WallSegments>
    <WallSegment id="501" name="lab_north" x1="1" y1="6" x2="5" y2="6" bottom="0.2" top="2.2" texture_seed="501"/>
    <WallSegment id="502" name="lab_east" x1="8" y1="4" x2="8" y2="1" bottom="0.2" top="2.2" texture_seed="502"/>
    <WallSegment id="503" name="lab_south" x1="7" y1="0" x2="3" y2="0" bottom="0.2" top="2.2" texture_seed="503"/>
  </WallSegments>
  <Objects>
    <Object id="601" name="table" class="furniture" shape="box" x="2.0" y="1.0" z="0" yaw="1.5708" width="1.6" depth="0.8" height="0.75" picture_seed="601" obstacle="1"/>
    <Object id="602" name="shelf" class="furniture" shape="box" x="7.7" y="5.0" z="0" yaw="3.1416" width="1.0" depth="0.4" height="1.8" picture_seed="602" obstacle="1"/>
    <Object id="603" name="target_box" class="object" shape="box" x="7.45" y="5.0" z="1.0" yaw="3.1416" width="0.3" depth="0.2" height="0.25" picture_seed="603" obstacle="0"/>
    <Object id="604" name="mannequin_stand" class="furniture" shape="cylinder" x="0.6" y="5.3" z="0" yaw="-0.7854" width="0.4" depth="0.4" height="1.7" picture_seed="604" obstacle="1"/>
  </Objects>
  <Places>
    <Place id="701" name="start" x="1.2" y="3.0" theta="0"/>
    <Place id="702" name="goal" x="6.8" y="3.0" theta="0"/>
    <Place id="703" name="table_side" x="2.0" y="2.2" theta="-1.5708"/>
    <Place id="704" name="shelf_view" x="5.8" y="4.6" theta="0.3"/>
    <Place id="705" name="north_west" x="1.5" y="4.8" theta="1.5708"/>
    <Place id="706" name="south_east" x="6.5" y="1.0" theta="0"/>
  </Places>
  <Roadmap>
    <Node id="1" x="1.2" y="3.0"/>
    <Node id="2" x="4.0" y="3.0"/>
    <Node id="3" x="6.8" y="3.0"/>
    <Node id="4" x="1.5" y="4.8"/>
    <Node id="5" x="4.0" y="4.8"/>
    <Node id="6" x="6.2" y="4.6"/>
    <Node id="7" x="4.0" y="1.2"/>
    <Node id="8" x="6.5" y="1.0"/>
    <Edge from="1" to="2"/>
    <Edge from="2" to="3"/>
    <Edge from="1" to="4"/>
    <Edge from="4" to="5"/>
    <Edge from="5" to="6"/>
    <Edge from="2" to="5"/>
    <Edge from="3" to="6"/>
    <Edge from="2" to="7"/>
    <Edge from="7" to="8"/>
    <Edge from="3" to="8"/>
  </Roadmap>
  <Humans>
    <Human id="801" name="visitor" start="3.0" loop="0" stay="1" leg_radius="0.06" leg_spacing="0.25" height="1.75" width="0.5" picture_seed="801">
      <Waypoint x="4.3" y="5.4" speed="0.7" pause="0"/>
      <Waypoint x="4.3" y="0.7" speed="0.7" pause="0"/>
    </Human>
  </Humans>
</World>
