#include "graph/value.h"

#include <stdexcept>

namespace soma::graph {

void ValueTypeRegistry::add(ValueType type) {
    if (!type.save || !type.load) throw std::logic_error("value type " + type.name + " needs save and load");
    std::string name = type.name;
    if (!types_.emplace(name, std::move(type)).second)
        throw std::logic_error("value type " + name + " registered twice");
}

const ValueType* ValueTypeRegistry::find(const std::string& name) const {
    auto it = types_.find(name);
    return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> ValueTypeRegistry::names() const {
    std::vector<std::string> names;
    for (const auto& [name, type] : types_) names.push_back(name);
    return names;
}

} // namespace soma::graph
