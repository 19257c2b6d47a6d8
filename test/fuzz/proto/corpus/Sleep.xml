<Action name="Sleep" objectID="1" id="" taskID="" priority=""
        lambda="0.1" time="5.0, 1.0" version="1.0"
        description="Waits var_sleepTime seconds without busy-looping. objectID 1 is the robot itself, so no Resource reservation is made">
  <Plan>
    <Parameter type="Double" value="1.0" name="var_sleepTime"
               description="time to sleep [s]; a Task Parameter of the same name overrides it"/>
    <Block uiBlockType="Action" uiPosX="0" uiPosY="0" InitText="" ExeText="" EndText="" ErrorText=""/>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description="">
      <Block uiBlockType="Start" uiPosX="0" uiPosY="0" InitText="" ExeText="" EndText="" ErrorText=""/>
    </SingleTask>
    <SingleTask name="PS_uTaskSleep" category="PS" id="1" priority="NORMAL"
                description="non busy Sleep/wait for given time">
      <Parameter type="Double" value="var_sleepTime" name="sleepTime" description="time to sleep [s]"/>
      <Block uiBlockType="MicroTask" uiPosX="0" uiPosY="-50" InitText="" ExeText="" EndText="" ErrorText=""/>
    </SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="2" priority="" description="">
      <Block uiBlockType="Final" uiPosX="0" uiPosY="-100" InitText="" ExeText="" EndText="" ErrorText=""/>
    </SingleTask>
    <Connections>
      <Connect From="0" FromPos="3" To="1" ToPos="1"/>
      <Connect From="1" FromPos="3" To="2" ToPos="1"/>
    </Connections>
  </Plan>
</Action>
