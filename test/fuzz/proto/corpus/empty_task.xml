<Task name="emptyTask" id="" priority="0.5" permanent="0" replay="0" description="no tPlan at all">
  <Target id="1" name="robot" description=""/>
</Task>
