<Task name="traversal" id="" priority="0.5" permanent="0" replay="0" description="">
  <Action filename="../../../../etc/passwd" order="0" wall="0" last="1"/>
</Task>
