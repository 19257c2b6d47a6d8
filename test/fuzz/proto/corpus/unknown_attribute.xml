<Task name="unknownAttribute" id="" priority="0.5" permanent="0" replay="0"
      colour="blue" description="valid, but with an unknown attribute and an unknown tag">
  <Action filename="Sleep.xml" order="0" wall="0" last="1"/>
  <Deadline at="noon"/>
</Task>
