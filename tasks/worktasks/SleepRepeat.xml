<Plan>
  <!-- workTask: sleep `sleepTime` seconds `times` times (a counted loop of basic uTasks).
       Use from an aPlan: <SingleTask name="SleepRepeat" category="WorkTask" id="..."> with
       Parameters times / sleepTime and ReturnValue done (the number of sleeps made). -->
  <Parameter type="Integer" value="1" name="times" description="how many times to sleep (at least once)"/>
  <Parameter type="Double" value="1.0" name="sleepTime" description="length of one sleep [s]"/>
  <Parameter type="Integer" value="0" name="count" description="sleeps made so far"/>
  <Parameter type="Integer" value="0" name="enough" description="1 once count reached times"/>
  <ReturnValue type="Integer" value="0" name="done" description="sleeps made"/>
  <Block uiBlockType="Action" uiPosX="0" uiPosY="0" InitText="" ExeText="" EndText="" ErrorText=""/>
  <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description="">
    <Block uiBlockType="Start" uiPosX="0" uiPosY="0" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <SingleTask name="PS_uTaskSleep" category="PS" id="1" priority="NORMAL" description="one sleep">
    <Parameter type="Double" value="sleepTime" name="sleepTime" description="time to sleep [s]"/>
    <Block uiBlockType="MicroTask" uiPosX="0" uiPosY="-50" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <SingleTask name="PS_uTaskCounter" category="PS" id="2" priority="NORMAL" description="count it">
    <Parameter type="Integer" value="count" name="value" description="sleeps so far"/>
    <ReturnValue type="Integer" value="count" name="result" description="one more"/>
    <Block uiBlockType="MicroTask" uiPosX="0" uiPosY="-100" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <SingleTask name="PS_uTaskSetVariable" category="PS" id="3" priority="NORMAL" description="report it">
    <Parameter type="Integer" value="count" name="value" description="sleeps so far"/>
    <ReturnValue type="Integer" value="done" name="result" description="the workTask's result"/>
    <Block uiBlockType="MicroTask" uiPosX="0" uiPosY="-150" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <SingleTask name="PS_uTaskCompare" category="PS" id="4" priority="NORMAL" description="enough?">
    <Parameter type="Integer" value="count" name="a" description=""/>
    <Parameter type="String" value="ge" name="op" description="count &gt;= times"/>
    <Parameter type="Integer" value="times" name="b" description=""/>
    <ReturnValue type="Integer" value="enough" name="result" description="1 when done"/>
    <Block uiBlockType="MicroTask" uiPosX="0" uiPosY="-200" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <SingleTask name="IF" category="FlowControl" id="5" priority="Normal" description="loop until enough">
    <Parameter type="Integer" value="enough" name="IFINPUT" description=""/>
    <Block uiBlockType="If" uiPosX="0" uiPosY="-250" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <SingleTask name="FINALSTATE" category="FlowControl" id="6" priority="" description="">
    <Block uiBlockType="Final" uiPosX="0" uiPosY="-300" InitText="" ExeText="" EndText="" ErrorText=""/>
  </SingleTask>
  <Connections>
    <Connect From="0" FromPos="3" To="1" ToPos="1"/>
    <Connect From="1" FromPos="3" To="2" ToPos="1"/>
    <Connect From="2" FromPos="3" To="3" ToPos="1"/>
    <Connect From="3" FromPos="3" To="4" ToPos="1"/>
    <Connect From="4" FromPos="3" To="5" ToPos="1"/>
    <Connect From="5" FromPos="2" To="6" ToPos="1"/>
    <Connect From="5" FromPos="3" To="1" ToPos="2"/>
  </Connections>
</Plan>
