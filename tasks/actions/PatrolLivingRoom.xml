<Action name="PatrolLivingRoom" objectID="" id="" taskID="" priority=""
        location="2.0, 6.0, 1.57" sigma="0.1, 0.1, 0.2"
        lambda="0.2" time="3.0, 0.5" version="1.0"
        description="Looks around the living room for a moment. Shipped for 'actionpool demo'.">
  <Plan>
    <Parameter type="Double" value="2.0" name="var_sleepTime"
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
