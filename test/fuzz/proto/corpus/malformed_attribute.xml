<Action name="BrokenQuote" objectID="1" id="" taskID=""
        priority="0.5 lambda="0.1" description="missing quote">
  <Plan/>
</Action>
