#pragma once
// What the protocol state machine (protocol.hpp) and the executor (executor.hpp) send through:
// one publish() per message type.
// The DDS adaptor implements it with one DataWriter per topic (idl/README.md lists the topics and
// their QoS); tests use the in-memory bus of memory_transport.hpp.
//
// Receiving is not part of this interface: whoever owns the transport calls
// Protocol::onHeartbeat / onChoice / onDigest with what arrives and Protocol::tick with the
// time, all from one thread, so the protocol needs no locks. publish() is called from inside
// those calls; an implementation therefore must not call back into the protocol from publish()
// (queue, or hand the sample to a DataWriter, and return).
//
// What the protocol assumes of delivery, per message type, is written on each method. Nothing
// here reports failure: a message that could not be sent is the network's loss, which the
// protocol tolerates as described; an implementation logs it and returns.

#include "dodge/agent/messages.hpp"

namespace dodge::agent {

class Transport {
 public:
  virtual ~Transport();

  // Sends a liveness beat to every other robot (topic rt/dodge/heartbeats, best effort, keep
  // last). A lost beat is superseded by the next one; the protocol sends one every
  // timing.heartbeat_period_ms and judges peers only by beats received.
  virtual void publish(const Heartbeat& message) = 0;

  // Sends one planning decision (topic rt/dodge/choices, reliable, transient local, keep all).
  // The protocol needs every choice delivered eventually to every robot, late joiners
  // included, but accepts any order and repeated deliveries: it orders choices by (round, id)
  // and drops duplicates itself. A delivery back to the sender is allowed (dropped there as a
  // duplicate).
  virtual void publish(const NodeChoice& message) = 0;

  // Sends the sender's replica digest after one of its own choices (topic rt/dodge/digests,
  // same QoS as choices), so that peers and the monitor detect diverging replicas. Same
  // delivery expectations as NodeChoice; a lost digest loses one check, never the plan.
  virtual void publish(const ReplicaDigest& message) = 0;

  // Sends this robot's subarea and route once planning has ended (topic rt/dodge/plans,
  // reliable, transient local, the latest per writer), so that a monitor that starts later
  // still gets it.
  virtual void publish(const Plan& message) = 0;

  // Sends how far along its route this robot is (topic rt/dodge/progress, reliable, latest
  // per writer): a reader may skip intermediate values, never the last one.
  virtual void publish(const Progress& message) = 0;

  // Re-planning after a death (replan.hpp; topics rt/dodge/replan_acks and replan_commits,
  // reliable, transient local, keep all): delivered eventually, to late joiners too, in any
  // order, maybe more than once.
  virtual void publish(const ReplanAck& message) = 0;
  virtual void publish(const ReplanCommit& message) = 0;

  // Whether this robot may go from joining to planning once it has heard every peer. The DDS
  // adaptor says no while its own endpoints are not yet matched with every peer (it holds its
  // heartbeats meanwhile, DdsNode::holdJoiningHeartbeatsUntilMatched), so that the robot's plan
  // starts when the fleet's can. Asked from the protocol's thread, often: must be cheap.
  virtual bool readyToPlan() { return true; }

 protected:
  Transport() = default;
  Transport(const Transport&) = default;
  Transport& operator=(const Transport&) = default;
};

}  // namespace dodge::agent
