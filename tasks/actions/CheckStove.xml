<Action name="CheckStove" objectID="" id="" taskID="" priority=""
        location="6.0, 1.5, -1.57" sigma="0.1, 0.1, 0.2"
        lambda="0.2" time="1.0, 0.1" version="1.0"
        description="Checks that the stove is turned off. Shipped for 'actionpool demo'.">
  <Plan>
    <Parameter type="Double" value="1.0" name="var_sleepTime"
               description="how long the work at the spot takes [s]; a Task Parameter of the same name overrides it"/>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description=""/>
    <SingleTask name="PS_uTaskSleep" category="PS" id="1" priority="NORMAL" description="the work at the spot">
      <Parameter type="Double" value="var_sleepTime" name="sleepTime" description="time to sleep [s]"/>
    </SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="2" priority="" description=""/>
    <Connections>
      <Connect From="0" FromPos="3" To="1" ToPos="1"/>
      <Connect From="1" FromPos="3" To="2" ToPos="1"/>
    </Connections>
  </Plan>
</Action>
