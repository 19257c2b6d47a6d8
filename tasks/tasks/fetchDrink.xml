<Task name="fetchDrink" id="" priority="0.9" permanent="0" replay="0"
      description="Fetch a drink (thesis Figure 5.7): water or coffee, whichever is cheaper from where the robot is, then bring it to the sofa">
  <Action filename="GetWater.xml" order="0" wall="0" last="0"/>
  <Action filename="GetCoffee.xml" order="0" wall="0" last="0"/>
  <Action filename="" wall="1" order="1" last="0"/>
  <Action filename="BringDrink.xml" order="2" wall="0" last="0"/>
  <Action filename="" wall="1" order="3" last="1"/>
</Task>
