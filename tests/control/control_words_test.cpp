// The control-word layer (src/frontend/control_words.*): which skeleton each
// construct of notes/control.md gets, with the clause groups the model will read
// in its leaves; that commands without control words are left to the front end as
// before; and the located errors of bad control wording. No model is needed: the
// leaves are shown as the text stage's clause groups ("[find the s0]").
#include <gtest/gtest.h>

#include "control_words.hpp"

namespace nlbtc::frontend::control {
namespace {

struct Case {
  const char* line;
  const char* skeleton;
};
// The command names the test in ctest's list (gtest would print the bytes of the
// struct, pointers included, so the name would change from run to run).
void PrintTo(const Case& c, std::ostream* os) { *os << c.line; }

std::string skeleton_of(const std::string& line) {
  const Result result = structure(line, {});
  std::string errors;
  for (const text::TextError& e : result.errors) errors += std::to_string(e.offset + 1) + ": " + e.message + "\n";
  if (!errors.empty()) return "errors: " + errors;
  if (!result.structure) return "no control words";
  return describe(*result.structure);
}

class Skeleton : public ::testing::TestWithParam<Case> {};

TEST_P(Skeleton, IsTheOneTheWordsSay) { EXPECT_EQ(skeleton_of(GetParam().line), GetParam().skeleton); }

INSTANTIATE_TEST_SUITE_P(Constructs, Skeleton, ::testing::Values(
    Case{"wait 5 seconds",
         "( seq ( sleep ( 5 s ) ) )"},
    Case{"pause for 2 secs then come up 1 meter",
         "( seq ( sleep ( 2 s ) ) [move s0 in the z direction] )"},
    Case{"wait half a minute",
         "( seq ( sleep ( 30 s ) ) )"},
    Case{"wait 500ms",
         "( seq ( sleep ( 500 ms ) ) )"},
    Case{"after 3 seconds, grab the marker",
         "( seq ( delay ( 3 s ) [grab the s0] ) )"},
    Case{"find the flare within 30 seconds",
         "( seq ( timeout ( 30 s ) [find the s0] ) )"},
    Case{"look for the gate, give up after a minute",
         "( seq ( timeout ( 1 min ) [look for the s0] ) )"},
    Case{"if you find the orange buoy grab it, otherwise say \"lost\"",
         "( seq ( if [find the s0] [grab s1] [say s2] ) )"},
    Case{"if you see the gate go through it",
         "( seq ( if [find the s0] [do the gate task] ) )"},
    Case{"unless you see the gate, turn around",
         "( seq ( if ( invert [find the s0] ) [yaw s1 degrees] ) )"},
    Case{"if you don't find the buoy, come up 1 meter",
         "( seq ( if ( invert [find the s0] ) [move s1 in the z direction] ) )"},
    Case{"grab the wrench unless you see the net",
         "( seq ( if ( invert [find the s0] ) [grab the s1] ) )"},
    Case{"while you can see the buoy, move forward 1 meter",
         "( seq ( while [find the s0] [move s1 in the x direction] ) )"},
    Case{"while going forward 5 meters, look for the gate",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) )"},
    Case{"look for the red buoy while diving 3 meters",
         "( seq ( parallel -1 1 [look for the s0] [move s1 in the z direction] ) )"},
    Case{"go forward 10 meters and look for the flare at the same time",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) )"},
    Case{"keep searching for the gate until you find it",
         "( seq ( retry -1 [look for the s0] ) )"},
    Case{"keep turning left 30 degrees until you see the gate",
         "( seq ( retry -1 ( seq [yaw s0 degrees] [find the s1] ) ) )"},
    Case{"keep going forward 1 meter until it fails",
         "( seq ( until_failure [move s0 in the x direction] ) )"},
    Case{"turn left 90 degrees forever",
         "( seq ( repeat -1 [yaw s0 degrees] ) )"},
    Case{"keep going forward 2 meters and turning left 90 degrees",
         "( seq ( repeat -1 ( seq [move s0 in the x direction] [yaw s1 degrees] ) ) )"},
    Case{"forever: go forward 1 meter then turn around",
         "( seq ( repeat -1 ( seq [move s0 in the x direction] [yaw s1 degrees] ) ) )"},
    Case{"grab the marker only once",
         "( seq ( once [grab the s0] ) )"},
    Case{"say \"done\" even if it fails",
         "( seq ( force_success [say s0] ) )"},
    Case{"try to find the flare, carry on regardless, then go forward 2 meters",
         "( seq ( force_success [find the s0] ) [move s1 in the x direction] )"},
    Case{"grab the sample only once, even if it fails",
         "( seq ( force_success ( once [grab the s0] ) ) )"},
    Case{"keep trying to grab the net, give up after 30 seconds, otherwise say no net",
         "( seq ( fallback ( timeout ( 30 s ) ( retry -1 [grab the s0] ) ) [say s1] ) )"},
    Case{"if you find the buoy, grab it within 10 seconds, otherwise say lost",
         "( seq ( if [find the s0] ( timeout ( 10 s ) [grab s1] ) [say s2] ) )"},
    Case{"repeat 3 times: find the buoy within 10 seconds",
         "( seq ( repeat 3 ( timeout ( 10 s ) [find the s0] ) ) )"},
    Case{"patrol: go forward 2 meters then wait 3 seconds",
         "( seq [move s0 in the x direction] ( sleep ( 3 s ) ) )"},
    Case{"wait for 5 seconds",
         "( seq ( sleep ( 5 s ) ) )"},
    Case{"sleep 2 seconds",
         "( seq ( sleep ( 2 s ) ) )"},
    Case{"wait two seconds then dive 1 meter",
         "( seq ( sleep ( 2 s ) ) [move s0 in the z direction] )"},
    Case{"hang on for 3 seconds",
         "( seq ( sleep ( 3 s ) ) )"},
    Case{"wait 5 secs, then say hi",
         "( seq ( sleep ( 5 s ) ) [say s0] )"},
    Case{"in case you see the gate, go through it",
         "( seq ( if [find the s0] [do the gate task] ) )"},
    Case{"should you find the buoy, grab it",
         "( seq ( if [find the s0] [grab s1] ) )"},
    Case{"if the buoy is found, grab it",
         "( seq ( if [find the s0] [grab s1] ) )"},
    Case{"if you detect the flare then grab it otherwise come up 2 meters",
         "( seq ( if [find the s0] [grab s1] [move s2 in the z direction] ) )"},
    Case{"find the red buoy in under 30 seconds",
         "( seq ( timeout ( 30 s ) [find the s0] ) )"},
    Case{"take no more than 20 seconds to find the flare",
         "( seq ( timeout ( 20 s ) [find the s0] ) )"},
    Case{"find the buoy, timeout 30 seconds",
         "( seq ( timeout ( 30 s ) [find the s0] ) )"},
    Case{"search for the gate for up to a minute",
         "( seq ( timeout ( 1 min ) [look for the s0] ) )"},
    Case{"spend at most 30 seconds looking for the pipe",
         "( seq ( timeout ( 30 s ) [look for the s0] ) )"},
    Case{"grab the net and meanwhile say grabbing",
         "( seq ( parallel -1 1 [grab the s0] [say s1] ) )"},
    Case{"simultaneously go forward 3 meters and look for the buoy",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) )"},
    Case{"turn left 90 degrees repeatedly",
         "( seq ( repeat -1 [yaw s0 degrees] ) )"},
    Case{"loop forever: go forward 2 meters, turn around",
         "( seq ( repeat -1 ( seq [move s0 in the x direction] [yaw s1 degrees] ) ) )"},
    Case{"never stop turning left",
         "( seq ( repeat -1 [yaw s0 degrees] ) )"},
    Case{"just grab the marker once",
         "( seq ( once [grab the s0] ) )"},
    Case{"grab the marker once and only once",
         "( seq ( once [grab the s0] ) )"},
    Case{"go through the gate, ignore failure",
         "( seq ( force_success [do the gate task] ) )"},
    Case{"grab the net whether or not it works",
         "( seq ( force_success [grab the s0] ) )"},
    Case{"try to grab the net but carry on regardless",
         "( seq ( force_success [grab the s0] ) )"},
    Case{"say done no matter what happens",
         "( seq ( force_success [say s0] ) )"},
    Case{"keep looking for the flare",
         "( seq ( retry -1 [look for the s0] ) )"},
    Case{"keep diving 1 meter until you find the bin",
         "( seq ( retry -1 ( seq [move s0 in the z direction] [find the s1] ) ) )"},
    Case{"find the gate within 1.5 minutes",
         "( seq ( timeout ( 1.5 min ) [find the s0] ) )"},
    Case{"wait 90 s and then go forward 3 meters",
         "( seq ( sleep ( 90 s ) ) [move s0 in the x direction] )"},
    Case{"if you find the buoy, grab it and if you don't, say missing",
         "( seq ( if [find the s0] [grab s1] [say s2] ) )"},
    Case{"if you find the buoy grab it, if not say missing",
         "( seq ( if [find the s0] [grab s1] [say s2] ) )"},
    Case{"go forward 2 meters and, if you see the gate, go through it",
         "( seq [move s0 in the x direction] ( if [find the s1] [do the gate task] ) )"},
    Case{"if you see the gate: go through it, otherwise turn around",
         "( seq ( if [find the s0] [do the gate task] [yaw s1 degrees] ) )"},
    Case{"repeatedly say hello",
         "( seq ( repeat -1 [say s0] ) )"},
    Case{"after waiting 5 seconds, grab the net",
         "( seq ( sleep ( 5 s ) ) [grab the s0] )"},
    Case{"wait until you see the gate",
         "( seq ( retry -1 [find the s0] ) )"},
    Case{"go forward 2 m then pause for 3 s then turn right 90 degrees then wait 1 min",
         "( seq [move s0 in the x direction] ( sleep ( 3 s ) ) [yaw s1 degrees] ( sleep ( 1 min ) ) )"},
    Case{"find the buoy within thirty seconds",
         "( seq ( timeout ( 30 s ) [find the s0] ) )"},
    Case{"within 10 seconds, grab the net, otherwise say failed",
         "( seq ( timeout ( 10 s ) ( fallback [grab the s0] [say s1] ) ) )"},
    Case{"dive 3 meters, and while diving look for the red buoy",
         "( seq ( parallel -1 1 [move s0 in the z direction] [look for the s1] ) )"},
    Case{"while turning right 90 degrees look for the gate",
         "( seq ( parallel -1 1 [yaw s0 degrees] [look for the s1] ) )"},
    Case{"unless you find the gate within 20 seconds, come up 1 meter",
         "( seq ( if ( invert ( timeout ( 20 s ) [find the s0] ) ) [move s1 in the z direction] ) )"},
    Case{"if you cannot find the gate, turn around",
         "( seq ( if ( invert [find the s0] ) [yaw s1 degrees] ) )"},
    Case{"grab the wrench, and do it only once",
         "( seq ( once [grab the s0] ) )"},
    Case{"keep trying to grab the net up to 3 times, then wait 5 seconds",
         "( seq [keep trying to grab the s0 up to 3 times] ( sleep ( 5 s ) ) )"},
    Case{"retry grabbing the net forever",
         "( seq ( retry -1 [grab the s0] ) )"},
    Case{"repeat forever: say ping",
         "( seq ( repeat -1 [say s0] ) )"},
    Case{"repeat the following forever: go forward 1 meter, turn left 90 degrees",
         "( seq ( repeat -1 ( seq [move s0 in the x direction] [yaw s1 degrees] ) ) )"},
    Case{"go forward 2 meters, then wait for 3 seconds, and then come up 1 meter",
         "( seq [move s0 in the x direction] ( sleep ( 3 s ) ) [move s1 in the z direction] )"},
    Case{"if the gate is visible go through it else turn around",
         "( seq ( if [find the s0] [do the gate task] [yaw s1 degrees] ) )"},
    Case{"if you can see the red buoy, grab it",
         "( seq ( if [find the s0] [grab s1] ) )"},
    Case{"find the buoy and grab it within 20 seconds",
         "( seq [find the s0] ( timeout ( 20 s ) [grab s1] ) )"},
    Case{"try for 30 seconds to find the flare",
         "( seq ( timeout ( 30 s ) [find the s0] ) )"},
    Case{"attempt to grab the net 3 times even if it fails",
         "( seq ( force_success [grab the s0 3 times] ) )"},
    Case{"wait 2.5 s",
         "( seq ( sleep ( 2.5 s ) ) )"},
    Case{"wait 1 second then say go",
         "( seq ( sleep ( 1 s ) ) [say s0] )"},
    Case{"if you find the flare say found it otherwise say nothing",
         "( seq ( if [find the s0] [say s1] [say s2] ) )"},
    Case{"if you see the marker, grab it, then bring it back, otherwise turn around and go forward 2 meters",
         "( seq ( if [find the s0] ( seq [grab s1] [bring s2] ) ( seq [yaw s3 degrees] [move s4 in the x direction] ) ) )"},
    Case{"do the gate task only once",
         "( seq ( once [do the gate task] ) )"},
    Case{"do the goal task within 2 minutes",
         "( seq ( timeout ( 2 min ) [do the goal task] ) )"},
    Case{"keep on turning left 10 degrees until you see the buoy",
         "( seq ( retry -1 ( seq [yaw s0 degrees] [find the s1] ) ) )"},
    Case{"turn right 45 degrees until you find the gate",
         "( seq ( retry -1 ( seq [yaw s0 degrees] [find the s1] ) ) )"},
    Case{"look around for the gate until you find it",
         "( seq ( retry -1 [look for the s0] ) )"},
    Case{"while searching for the buoy, go forward 5 meters",
         "( seq ( parallel -1 1 [look for the s0] [move s1 in the x direction] ) )"},
    Case{"move forward 2 meters while looking for the buoy",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) )"},
    Case{"pause for a sec",
         "( seq ( sleep ( 1 s ) ) )"},
    Case{"wait for ten seconds",
         "( seq ( sleep ( 10 s ) ) )"},
    Case{"wait 3 minutes then turn around",
         "( seq ( sleep ( 3 min ) ) [yaw s0 degrees] )"},
    Case{"after 30 seconds come up 2 meters and say done",
         "( seq ( delay ( 30 s ) ( seq [move s0 in the z direction] [say s1] ) ) )"},
    Case{"after 1 minute, if you haven't found the buoy, come up",
         "( seq ( delay ( 1 min ) ( if ( invert [find the s0] ) [come up] ) ) )"},
    Case{"if you find the buoy, say found, else if you find the gate, go through it, else turn around",
         "( seq ( if [find the s0] [say s1] ( if [find the s2] [do the gate task] [yaw s3 degrees] ) ) )"},
    Case{"wiat 5 secnds",
         "( seq ( sleep ( 5 s ) ) )"},
    Case{"find the flare withn 30 seconds",
         "( seq ( timeout ( 30 s ) [find the s0] ) )"},
    Case{"turn left 90 degrees forver",
         "( seq ( repeat -1 [yaw s0 degrees] ) )"},
    Case{"go forward 2 meters whiel looking for the buoy",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) )"},
    Case{"if the buoy is not there, come up 1 meter",
         "( seq ( if ( invert [find the s0] ) [move s1 in the z direction] ) )"},
    Case{"if there's a flare, grab it",
         "( seq ( if [find the s0] [grab s1] ) )"},
    Case{"if there is no gate, turn around",
         "( seq ( if ( invert [find s0] ) [yaw s1 degrees] ) )"},
    Case{"while the gate isn't visible, turn left 10 degrees",
         "( seq ( while ( invert [find the s0] ) [yaw s1 degrees] ) )"},
    Case{"if the red buoy isn't there say lost",
         "( seq ( if ( invert [find the s0] ) [say s1] ) )"},
    Case{"stop for 5 seconds then go forward 1 meter",
         "( seq ( sleep ( 5 s ) ) [move s0 in the x direction] )"},
    Case{"look for the gate, keep searching until you find it",
         "( seq [look for the s0] ( retry -1 [look for s1] ) )"},
    Case{"find the gate and keep searching until you find it",
         "( seq [find the s0] ( retry -1 [look for s1] ) )"},
    Case{"grab the net, carry on regardless",
         "( seq ( force_success [grab the s0] ) )"},
    Case{"dive 2 meters and give up after 10 seconds",
         "( seq ( timeout ( 10 s ) [move s0 in the z direction] ) )"},
    Case{"pause 3 seconds",
         "( seq ( sleep ( 3 s ) ) )"},
    Case{"if you don't find the buoy, say \"not found\"",
         "( seq ( if ( invert [find the s0] ) [say s1] ) )"},
    Case{"say \"hello\" only once",
         "( seq ( once [say s0] ) )"},
    Case{"turn left 90 degrees, forever",
         "( seq ( repeat -1 [yaw s0 degrees] ) )"},
    Case{"keep saying \"ping\"",
         "( seq ( repeat -1 [say s0] ) )"},
    Case{"find the buoy until you find it",
         "( seq ( retry -1 [find the s0] ) )"},
    Case{"grab the net until it fails",
         "( seq ( until_failure [grab the s0] ) )"},
    Case{"go forward 2 meters, then turn left 90 degrees, repeat forever",
         "( seq ( repeat -1 ( seq [move s0 in the x direction] [yaw s1 degrees] ) ) )"},
    Case{"try to find the gate within 1 minute, and if that fails, surface 3 meters",
         "( seq ( fallback ( timeout ( 1 min ) [find the s0] ) [move s1 in the z direction] ) )"},
    Case{"if you find the flare, say \"found\" and grab it, else say \"nope\" and turn around",
         "( seq ( if [find the s0] ( seq [say s1] [grab s2] ) ( seq [say s3] [yaw s4 degrees] ) ) )"},
    Case{"wait 2 s, go forward 1 m, wait 2 s, go back 1 m",
         "( seq ( sleep ( 2 s ) ) [move s0 in the x direction] ( sleep ( 2 s ) ) [move s1 in the x direction] )"},
    Case{"grab the buoy if you can",
         "( seq ( force_success [grab the s0] ) )"},
    Case{"find the red buoy and, while you do, say \"searching\"",
         "( seq ( parallel -1 1 [find the s0] [say s1] ) )"},
    Case{"while you look for the buoy, go forward 10 meters",
         "( seq ( parallel -1 1 [look for the s0] [move s1 in the x direction] ) )"},
    Case{"dive 2 meters, find the buoy within 30 seconds, and if you find it grab it, otherwise come up 2 meters",
         "( seq [move s0 in the z direction] ( timeout ( 30 s ) [find the s1] ) ( if [find s2] [grab s3] [move s4 in the z direction] ) )"},
    Case{"first wait 10 seconds, then go through the gate",
         "( seq ( sleep ( 10 s ) ) [do the gate task] )"},
    Case{"go through the gate, then wait 5 seconds, then head to the goal only once",
         "( seq [do the gate task] ( sleep ( 5 s ) ) ( once [do the goal task] ) )"},
    Case{"say \"start\", wait 2 seconds, and say \"go\"",
         "( seq [say s0] ( sleep ( 2 s ) ) [say s1] )"},
    Case{"if you see the red buoy then grab it and bring it back",
         "( seq ( if [find the s0] ( seq [grab s1] [bring s2] ) ) )"},
    Case{"keep trying to find the buoy, but give up after 1 minute",
         "( seq ( timeout ( 1 min ) ( retry -1 [find the s0] ) ) )"},
    Case{"search for the buoy for 2 minutes, and if you can't find it, go to the goal",
         "( seq ( fallback ( timeout ( 2 min ) [look for the s0] ) [do the goal task] ) )"},
    Case{"do the gate task, even if it fails, then do the goal task",
         "( seq ( force_success [do the gate task] ) [do the goal task] )"},
    Case{"forever, look for the flare and say \"flare\"",
         "( seq ( repeat -1 ( seq [look for the s0] [say s1] ) ) )"},
    Case{"grab the net, if you fail, say \"help\"",
         "( seq ( fallback [grab the s0] [say s1] ) )"},
    Case{"at the same time, go forward 5 meters and say \"moving\"",
         "( seq ( parallel -1 1 [move s0 in the x direction] [say s1] ) )"},
    Case{"clean the lens twice, then wait 3 seconds",
         "( seq [clean the s0 2 times] ( sleep ( 3 s ) ) )"},
    Case{"turn left 45 degrees 3 times and then wait 10 seconds",
         "( seq [yaw s0 degrees 3 times] ( sleep ( 10 s ) ) )"},
    Case{"wait for 3 secs",
         "( seq ( sleep ( 3 s ) ) )"},
    Case{"wait 3 seconds, then keep turning left until you see the gate",
         "( seq ( sleep ( 3 s ) ) ( retry -1 ( seq [yaw s0 degrees] [find the s1] ) ) )"},
    Case{"after you find the buoy, wait 2 seconds and grab it",
         "( seq [find the s0] ( sleep ( 2 s ) ) [grab s1] )"},
    Case{"find the buoy and then grab it, but do it within 20 seconds",
         "( seq [find the s0] ( timeout ( 20 s ) [grab s1] ) )"},
    Case{"if you don't find the red buoy within 30 seconds, come up 2 meters",
         "( seq ( if ( invert ( timeout ( 30 s ) [find the s0] ) ) [move s1 in the z direction] ) )"},
    Case{"if you find the gate go through it otherwise go to the goal",
         "( seq ( if [find the s0] [do the gate task] [do the goal task] ) )"},
    Case{"if the gate is found, pass through it",
         "( seq ( if [find the s0] [do the gate task] ) )"},
    Case{"if you grabbed the net, say got it",
         "( seq ( if [grab the s0] [say s1] ) )"},
    Case{"if the net is there, grab it, if not, say no net",
         "( seq ( if [find the s0] [grab s1] [say s2] ) )"},
    Case{"if you find the bin, clean it, else say \"no bin\"",
         "( seq ( if [find the s0] [clean s1] [say s2] ) )"},
    Case{"If you see a red buoy, grab it.",
         "( seq ( if [find the s0] [grab s1] ) )"},
    Case{"if you can find the flare, say \"flare\" otherwise say \"no flare\"",
         "( seq ( if [find the s0] [say s1] [say s2] ) )"},
    Case{"go forward 3 m while saying \"moving\"",
         "( seq ( parallel -1 1 [move s0 in the x direction] [say s1] ) )"},
    Case{"say \"scanning\" while you turn left 180 degrees",
         "( seq ( parallel -1 1 [say s0] [yaw s1 degrees] ) )"},
    Case{"go forward 2 meters and at the same time look for the gate",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) )"},
    Case{"dive 5 meters while searching for the sample",
         "( seq ( parallel -1 1 [move s0 in the z direction] [look for the s1] ) )"},
    Case{"keep going forward 1 meter forever",
         "( seq ( repeat -1 [move s0 in the x direction] ) )"},
    Case{"turn right 30 degrees forever",
         "( seq ( repeat -1 [yaw s0 degrees] ) )"},
    Case{"go forward 1 meter then turn left 90 degrees, and do that forever",
         "( seq ( repeat -1 ( seq [move s0 in the x direction] [yaw s1 degrees] ) ) )"},
    Case{"find the net once",
         "( seq ( once [find the s0] ) )"},
    Case{"say \"hi\" once only",
         "( seq ( once [say s0] ) )"},
    Case{"grab the sample just one time",
         "( seq ( once [grab the s0] ) )"},
    Case{"pick up the net, even if that fails head to the goal",
         "( seq ( force_success [pick up the s0] ) [do the goal task] )"},
    Case{"bring the sample back even if it fails",
         "( seq ( force_success [bring the s0] ) )"},
    Case{"go through the gate even if you can't",
         "( seq ( force_success [do the gate task] ) )"},
    Case{"find the flare within 10 seconds, and grab it even if it fails",
         "( seq ( timeout ( 10 s ) [find the s0] ) ( force_success [grab s1] ) )"},
    Case{"wait 10 seconds before you go through the gate",
         "( seq ( sleep ( 10 s ) ) [do the gate task] )"},
    Case{"wait for 30 seconds, then if you see the buoy grab it",
         "( seq ( sleep ( 30 s ) ) ( if [find the s0] [grab s1] ) )"},
    Case{"give up on finding the buoy after 20 seconds",
         "( seq ( timeout ( 20 s ) [find the s0] ) )"},
    Case{"look for the gate for at most 45 seconds",
         "( seq ( timeout ( 45 s ) [look for the s0] ) )"},
    Case{"go to the gate, and if you can't get through it within 30 seconds, come up 1 meter",
         "( seq [do the gate task] ( if ( invert ( timeout ( 30 s ) [do the gate task] ) ) [move s0 in the z direction] ) )"},
    Case{"keep turning left 45 degrees until you see the buoy, then grab it",
         "( seq ( retry -1 ( seq [yaw s0 degrees] [find the s1] ) ) [grab s2] )"},
    Case{"after 5 seconds, keep going forward 1 meter forever",
         "( seq ( delay ( 5 s ) ( repeat -1 [move s0 in the x direction] ) ) )"},
    Case{"while going forward 10 meters, look for the buoy, and if you find it, grab it",
         "( seq ( parallel -1 1 [move s0 in the x direction] [look for the s1] ) ( if [find s2] [grab s3] ) )"},
    Case{"only once, if you see the gate, go through it",
         "( seq ( once ( if [find the s0] [do the gate task] ) ) )"},
    Case{"every 5 seconds, say ping",
         "( seq ( repeat -1 ( seq [say s0] ( sleep ( 5 s ) ) ) ) )"},
    Case{"say ping every 10 seconds",
         "( seq ( repeat -1 ( seq [say s0] ( sleep ( 10 s ) ) ) ) )"},
    Case{"dive 2 meters, wait 5 seconds, come up 2 meters, forever",
         "( seq ( repeat -1 ( seq [move s0 in the z direction] ( sleep ( 5 s ) ) [move s1 in the z direction] ) ) )"},
    Case{"if you find the sample within a minute bring it back, otherwise head to the goal",
         "( seq ( if ( timeout ( 1 min ) [find the s0] ) [bring s1] [do the goal task] ) )"}));

// Without a control word the command goes the way it went before (the text
// stage's own sequence, fallback and "once you" handling).
TEST(ControlWords, PlainCommandsAreLeftAlone) {
  EXPECT_EQ(skeleton_of("find the red buoy then grab it"), "no control words");
  EXPECT_EQ(skeleton_of("find the buoy, otherwise say lost"), "no control words");
  EXPECT_EQ(skeleton_of("once you find the buoy, grab it"), "no control words");
  EXPECT_EQ(skeleton_of("keep trying to grab the net up to 3 times"), "no control words");
  EXPECT_EQ(skeleton_of("find the wait marker"), "no control words");
}

struct Refusal {
  const char* line;
  int column;
  const char* message;
};
void PrintTo(const Refusal& r, std::ostream* os) { *os << r.line; }

class Refused : public ::testing::TestWithParam<Refusal> {};

TEST_P(Refused, WithALocatedError) {
  const Result result = structure(GetParam().line, {});
  EXPECT_FALSE(result.structure.has_value());
  ASSERT_FALSE(result.errors.empty()) << GetParam().line;
  EXPECT_EQ(result.errors.front().offset + 1, static_cast<std::size_t>(GetParam().column));
  EXPECT_EQ(result.errors.front().message, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(BadControlWords, Refused, ::testing::Values(
    Refusal{"wait", 1,
            "\"wait\": expected how long to wait (for example \"wait 5 seconds\")"},
    Refusal{"wait -5 seconds", 6,
            "a duration must be more than zero, found \"-5 seconds\""},
    Refusal{"wait 5 meters", 6,
            "expected a duration (seconds, milliseconds or minutes), found \"5 meters\""},
    Refusal{"find the flare within 3 meters", 23,
            "expected a duration (seconds, milliseconds or minutes), found \"3 meters\""},
    Refusal{"forever", 1,
            "\"forever\" has no step before it to apply to"},
    Refusal{"even if it fails", 1,
            "\"even if it fails\" has no step before it to apply to"},
    Refusal{"if, otherwise", 1,
            "expected a condition after \"if\""},
    Refusal{"within 30 seconds", 1,
            "expected something to do after \"within\""},
    Refusal{"if banana, wait", 12,
            "\"wait\": expected how long to wait (for example \"wait 5 seconds\")"},
    Refusal{"wait 5 seconds and dance", 16,
            "cannot understand \"and dance\" after \"wait 5 seconds\""},
    Refusal{"otherwise keep until", 16,
            "expected when to stop after \"until\""},
    Refusal{"keep until it fails", 1,
            "expected an action in \"keep until it fails\""},
    Refusal{"grab the net until", 14,
            "expected when to stop after \"until\""},
    Refusal{"keep forever", 1,
            "expected an action in \"keep forever\""},
    Refusal{"while the buoy is visible keep going forward 1 meter", 1,
            "cannot loop \"while the buoy is visible\": BehaviorTree.CPP checks an action such as find only "
            "once there, so the robot would never stop; say how many times (\"go forward 1 meter 5 times\") "
            "or until what (\"keep going forward 1 meter until you find the gate\")"}));

// The leaves' words keep the bytes of the line they came from, so an error in a
// leaf points at what the operator typed (a rewritten word at the word it replaces).
TEST(ControlWords, LeafSourcesPointIntoTheLine) {
  const std::string line = "if you see the red buoy, grab it within 10 seconds";
  const Result result = structure(line, {});
  ASSERT_TRUE(result.structure.has_value());
  const text::Utterance& u = result.structure->utterance;
  ASSERT_EQ(u.joined(), "find the s0 then grab s1");
  EXPECT_EQ(line.substr(u.token_sources[0].begin, u.token_sources[0].end - u.token_sources[0].begin), "see");
  EXPECT_EQ(line.substr(u.token_sources[2].begin, u.token_sources[2].end - u.token_sources[2].begin), "red buoy");
  ASSERT_EQ(u.values.size(), 2u);
  EXPECT_EQ(std::get<ast::String>(u.values[1].value).text, "red buoy");  // "it": the object named before
  EXPECT_EQ(line.substr(u.values[0].source.begin, u.values[0].source.end - u.values[0].source.begin), "red buoy");
  EXPECT_EQ(result.structure->leaf_of_group, (std::vector<std::size_t>{0, 1}));
}

// A routine label stays the front end's; "forever:" is no routine.
TEST(ControlWords, ControlLabelsAreNoRoutines) {
  EXPECT_TRUE(is_control_label("forever"));
  EXPECT_FALSE(is_control_label("patrol"));
}

// assemble() puts the decoded steps of each clause group into the skeleton: a leaf
// of several steps is spliced into a sequence and wrapped in one elsewhere.
TEST(ControlWords, AssemblePutsStepsIntoTheSkeleton) {
  const Result result = structure("if you find the buoy, grab it and bring it back, otherwise say lost", {});
  ASSERT_TRUE(result.structure.has_value());
  const std::vector<std::vector<std::string>> steps = {
      {"(", "find", ")"}, {"(", "grab", ")"}, {"(", "bring", ")"}, {"(", "say", ")"}};
  std::string lf;
  for (const std::string& token : assemble(*result.structure, steps)) lf += (lf.empty() ? "" : " ") + token;
  EXPECT_EQ(lf, "( seq ( if ( find ) ( seq ( grab ) ( bring ) ) ( say ) ) )");
}

}  // namespace
}  // namespace nlbtc::frontend::control
