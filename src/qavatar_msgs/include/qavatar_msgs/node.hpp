#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "qavatar_msgs/logging.hpp"
#include "qavatar_msgs/qos.hpp"
#include "qavatar_msgs/type_support.hpp"

namespace qavatar_msgs {

struct NodeOptions {
  // DDS domain; -1 reads ROS_DOMAIN_ID (default 0). Valid range 0..232.
  int domain_id = -1;
  // Fast DDS XML profiles file to load before creating entities (empty: none).
  std::string qos_profiles_file;
};

namespace detail {
struct NodeImpl;
class Writer;
class Reader;
using TypeFactory = std::function<eprosima::fastdds::dds::TopicDataType*()>;
}  // namespace detail

// Domain id from ROS_DOMAIN_ID (0 when unset); throws ConfigError when it is not 0..232.
int domain_id_from_environment();

template <typename T>
class Publisher;
template <typename T>
class Subscription;

// One DDS participant per process, named after the node. Entities created from it keep the
// participant alive, so destruction order does not matter. Construction failures throw
// (ConfigError for bad options, std::runtime_error when DDS refuses an entity).
class Node {
 public:
  explicit Node(const std::string& name, const NodeOptions& options = {});
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const;
  int domain_id() const;
  const Logger& logger() const;

  template <typename T>
  std::unique_ptr<Publisher<T>> create_publisher(const std::string& topic, const Qos& qos) {
    return std::unique_ptr<Publisher<T>>(new Publisher<T>(make_writer(
        topic, TypeSupportOf<T>::kName, [] { return new typename TypeSupportOf<T>::PubSubType(); },
        qos)));
  }

  // `callback` runs on a DDS listener thread, once per valid sample, in arrival order.
  // An exception it throws is caught, counted and logged (throttled); the node keeps running.
  template <typename T>
  std::unique_ptr<Subscription<T>> create_subscription(const std::string& topic, const Qos& qos,
                                                       std::function<void(const T&)> callback) {
    return std::unique_ptr<Subscription<T>>(new Subscription<T>(make_reader(
        topic, TypeSupportOf<T>::kName, [] { return new typename TypeSupportOf<T>::PubSubType(); },
        qos,
        [cb = std::move(callback)](const void* sample) { cb(*static_cast<const T*>(sample)); })));
  }

 private:
  std::unique_ptr<detail::Writer> make_writer(const std::string& topic, const char* type_name,
                                              const detail::TypeFactory& factory, const Qos& qos);
  std::unique_ptr<detail::Reader> make_reader(const std::string& topic, const char* type_name,
                                              const detail::TypeFactory& factory, const Qos& qos,
                                              std::function<void(const void*)> on_sample);
  std::shared_ptr<detail::NodeImpl> impl_;
};

namespace detail {

// Untyped DataWriter handle; the typed Publisher<T> is a thin wrapper over it.
class Writer {
 public:
  virtual ~Writer() = default;
  virtual bool write(const void* sample) = 0;
  virtual size_t matched() const = 0;
  virtual bool wait_for_acknowledgments(std::chrono::duration<double> timeout) = 0;
  virtual const std::string& topic() const = 0;
};

class Reader {
 public:
  virtual ~Reader() = default;
  virtual size_t matched() const = 0;
  virtual uint64_t received() const = 0;
  virtual uint64_t callback_errors() const = 0;
  virtual const std::string& topic() const = 0;
};

// Polls `count()` until it reaches `n` or the timeout passes.
bool wait_until_count(const std::function<size_t()>& count, size_t n,
                      std::chrono::duration<double> timeout);

}  // namespace detail

template <typename T>
class Publisher {
 public:
  // Reliable topics: false when the history stayed full for the QoS's max_blocking_time
  // (the caller decides whether to retry; nothing is overwritten). Best effort: always true
  // unless DDS fails.
  bool publish(const T& msg) { return writer_->write(&msg); }
  size_t matched() const { return writer_->matched(); }
  bool wait_for_matched(size_t n, std::chrono::duration<double> timeout) const {
    return detail::wait_until_count([this] { return matched(); }, n, timeout);
  }
  // Reliable topics: blocks until every matched reader acknowledged what was published.
  bool wait_for_acknowledgments(std::chrono::duration<double> timeout) {
    return writer_->wait_for_acknowledgments(timeout);
  }
  const std::string& topic() const { return writer_->topic(); }

 private:
  friend class Node;
  explicit Publisher(std::unique_ptr<detail::Writer> writer) : writer_(std::move(writer)) {}
  std::unique_ptr<detail::Writer> writer_;
};

template <typename T>
class Subscription {
 public:
  size_t matched() const { return reader_->matched(); }
  bool wait_for_matched(size_t n, std::chrono::duration<double> timeout) const {
    return detail::wait_until_count([this] { return matched(); }, n, timeout);
  }
  uint64_t received() const { return reader_->received(); }
  uint64_t callback_errors() const { return reader_->callback_errors(); }
  const std::string& topic() const { return reader_->topic(); }

 private:
  friend class Node;
  explicit Subscription(std::unique_ptr<detail::Reader> reader) : reader_(std::move(reader)) {}
  std::unique_ptr<detail::Reader> reader_;
};

}  // namespace qavatar_msgs
