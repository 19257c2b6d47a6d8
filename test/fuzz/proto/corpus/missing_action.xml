<Task name="missingAction" id="" priority="0.5" permanent="0" replay="0" description="">
  <Action filename="Sleep.xml" order="0" wall="0" last="0"/>
  <Action filename="" wall="1" order="1" last="0"/>
  <Action filename="NoSuchAction.xml" order="2" wall="0" last="1"/>
</Task>
