<Action name="TwoStarts" objectID="1" id="" taskID="" priority="" lambda="0.1" time="1, 0"
        description="broken on purpose (test/unit/proto)" version="1">
  <Plan>
    <Parameter type="Double" value="1.0" name="var_t" description=""/>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description="">
    </SingleTask>
    <SingleTask name="STARTSTATE" category="FlowControl" id="3" priority="" description="">
    </SingleTask>
    <SingleTask name="PS_uTaskSleep" category="PS" id="1" priority="" description="">
      <Parameter type="Double" value="var_t" name="sleepTime" description=""/>
    </SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="2" priority="" description="">
    </SingleTask>
    <Connections>
    <Connect From="0" FromPos="3" To="1" ToPos="1"/>
    <Connect From="3" FromPos="3" To="1" ToPos="1"/>
    <Connect From="1" FromPos="3" To="2" ToPos="1"/>
    </Connections>
  </Plan>
</Action>
