<Task name="remoteOk" id="" priority="0.5" permanent="1" replay="0" description="uses our additions">
  <Action filename="Sleep.xml" order="0" wall="0" last="1" pool="ptu" remote="mutual"/>
</Task>
