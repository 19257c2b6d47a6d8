<Task name="patrol" id="" priority="0.3" permanent="0" replay="1"
      description="Periodic patrol: hall, kitchen, living room, and again (shipped for 'actionpool demo')">
  <Action filename="PatrolHall.xml" order="0" wall="0" last="0"/>
  <Action filename="" wall="1" order="1" last="0"/>
  <Action filename="PatrolKitchen.xml" order="2" wall="0" last="0"/>
  <Action filename="" wall="1" order="3" last="0"/>
  <Action filename="PatrolLivingRoom.xml" order="4" wall="0" last="0"/>
  <Action filename="" wall="1" order="5" last="1"/>
</Task>
