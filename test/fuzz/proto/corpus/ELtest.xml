<ELheader threshold="0.9" objectID="" exeFilename="test_EL"
          description="Test EL added by the Template Action (thesis Appendix B): triggers at random; adds a Sleep Action to the PS pool and then removes itself">
  <RESPONSE command="addAction" filename="Sleep.xml" pool="PS" actionID=""/>
  <RESPONSE command="removeEL" filename="" pool="PS" actionID="" EL_ID="2"/>
</ELheader>
