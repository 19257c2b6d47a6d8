<Action name="MissingWorkTask" objectID="1" id="" taskID="" priority="" lambda="0.1" time="1, 0"
        description="broken on purpose (test/unit/proto)" version="1">
  <Plan>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description=""/>
    <SingleTask name="NoSuchWorkTask" category="WorkTask" id="1" priority="" description=""/>
    <SingleTask name="FINALSTATE" category="FlowControl" id="2" priority="" description=""/>
    <Connections>
      <Connect From="0" FromPos="3" To="1" ToPos="1"/>
      <Connect From="1" FromPos="3" To="2" ToPos="1"/>
    </Connections>
  </Plan>
</Action>
