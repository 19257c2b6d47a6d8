<ELheader threshold="2.0" objectID="" exeFilename="human_too_close"
          type="sideways" description="type must be above or below">
  <RESPONSE command="addAction" filename="Sleep.xml" pool="PS" actionID=""/>
</ELheader>
