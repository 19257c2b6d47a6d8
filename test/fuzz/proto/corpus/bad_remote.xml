<Task name="badRemote" id="" priority="0.5" permanent="0" replay="0" description="">
  <Action filename="Sleep.xml" order="0" wall="0" last="1" pool="ptu" remote="sometimes"/>
</Task>
