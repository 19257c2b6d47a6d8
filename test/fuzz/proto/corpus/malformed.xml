<Task name="malformed" id="" priority="0.5" permanent="0" replay="0"
      description="an Action entry that is never closed">
  <Action filename="Sleep.xml" order="0" wall="0" last="0">
    <Parameter type="Int" value="5" name="var_sleepTime" description=""/>
  <Action filename="" wall="1" order="1" last="1"/>
</Task>
