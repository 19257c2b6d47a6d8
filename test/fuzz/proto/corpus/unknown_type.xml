<Task name="unknownType" id="" priority="0.5" permanent="0" replay="0" description="">
  <Action filename="Sleep.xml" order="0" wall="0" last="1">
    <Parameter type="Banana" value="5" name="var_sleepTime" description=""/>
  </Action>
</Task>
