<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <ForceSuccess>
        <Grab val="bin"/>
      </ForceSuccess>
      <Fallback>
        <ForceFailure>
          <Gate/>
        </ForceFailure>
        <Say words="gate done"/>
      </Fallback>
      <Fallback>
        <RunOnce>
          <Goal/>
        </RunOnce>
        <Say words="again"/>
      </Fallback>
      <KeepRunningUntilFailure>
        <Find val="fish"/>
      </KeepRunningUntilFailure>
      <Repeat num_cycles="-1">
        <Sequence>
          <Gate/>
          <Inverter>
            <Goal/>
          </Inverter>
        </Sequence>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Say">
      <input_port name="words" type="std::string">what to say</input_port>
    </Action>
    <Action ID="Find">
      <input_port name="val" type="std::string">object to find</input_port>
    </Action>
    <Action ID="Grab">
      <input_port name="val" type="std::string">object to grab</input_port>
    </Action>
    <Action ID="Goal"/>
    <Action ID="Gate"/>
  </TreeNodesModel>
</root>
