<Action name="PhotographObject" objectID="1" id="" taskID="" priority=""
        lambda="0.1" time="30.0, 100.0" version="1.0"
        description="Drives the base to (var_x, var_y, var_theta), points the camera at world-model object var_objectID, takes a picture into the image store as var_handle and says var_text. The whole Action runs in the base's pool, so its aPlan drives the base itself (objectID 1: no separate reservation).">
  <Plan>
    <Parameter type="Double" value="0" name="var_x" description="where to stand [m]"/>
    <Parameter type="Double" value="0" name="var_y" description="where to stand [m]"/>
    <Parameter type="Double" value="0" name="var_theta" description="heading there [rad]"/>
    <Parameter type="Integer" value="0" name="var_objectID" description="world-model object to photograph"/>
    <Parameter type="String" value="photo" name="var_handle" description="image-store handle of the picture"/>
    <Parameter type="String" value="Picture taken" name="var_text" description="what the robot says afterwards"/>
    <ReturnValue type="Double" value="0" name="var_stamp" description="robot time of the picture"/>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description=""/>
    <SingleTask name="PS_uTaskGoto" category="PS" id="1" priority="NORMAL" description="drive there">
      <Parameter type="Double" value="var_x" name="x" description=""/>
      <Parameter type="Double" value="var_y" name="y" description=""/>
      <Parameter type="Double" value="var_theta" name="theta" description=""/>
      <Parameter type="Double" value="0.2" name="sigmaTheta" description="heading tolerance [rad]"/>
    </SingleTask>
    <SingleTask name="ptu_uTaskTakeImage" category="ptu" id="2" priority="NORMAL" description="point and shoot">
      <Parameter type="Integer" value="var_objectID" name="objectID" description=""/>
      <Parameter type="String" value="var_handle" name="handle" description=""/>
      <Parameter type="Double" value="0.2" name="settle" description="let the image settle [s]"/>
      <ReturnValue type="Double" value="var_stamp" name="stamp" description=""/>
    </SingleTask>
    <SingleTask name="PS_uTaskSay" category="PS" id="3" priority="NORMAL" description="tell the people around">
      <Parameter type="String" value="var_text" name="text" description=""/>
    </SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="4" priority="" description=""/>
    <Connections>
      <Connect From="0" FromPos="3" To="1" ToPos="1"/>
      <Connect From="1" FromPos="3" To="2" ToPos="1"/>
      <Connect From="2" FromPos="3" To="3" ToPos="1"/>
      <Connect From="3" FromPos="3" To="4" ToPos="1"/>
    </Connections>
  </Plan>
</Action>
