# sc_jam comes with its own issue; placeholder until then
