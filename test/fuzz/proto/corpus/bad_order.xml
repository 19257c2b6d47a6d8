<Task name="badOrder" id="" priority="0.5" permanent="0" replay="0"
      description="the third entry's order is not a number">
  <Action filename="Sleep.xml" order="0" wall="0" last="0"/>
  <Action filename="" wall="1" order="1" last="0"/>
  <Action filename="Sleep.xml"
          order="x" wall="0" last="1"/>
</Task>
