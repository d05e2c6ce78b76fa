// OMPL nearest-neighbour structures whose queries and updates are timed as
// prof::NearestNeighbour (profile.hpp).
#pragma once

#include "profile.hpp"

#include <iostream>  // NearestNeighborsGNATNoThreadSafety.h uses std::cout without including it
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>

#include <cstdint>
#include <vector>

namespace plan {
namespace prof {

// Every query and update timed (and queries counted into *counter when set).
template <typename T, template <typename> class Base>
class TimedNN : public Base<T> {
public:
    uint64_t *counter = nullptr;  // queries [count], may be null
    void add(const T &data) override {
        Scope sc(NearestNeighbour);
        Base<T>::add(data);
    }
    void add(const std::vector<T> &data) override {
        Scope sc(NearestNeighbour);
        Base<T>::add(data);
    }
    bool remove(const T &data) override {
        Scope sc(NearestNeighbour);
        return Base<T>::remove(data);
    }
    T nearest(const T &data) const override {
        if (counter) ++*counter;
        Scope sc(NearestNeighbour);
        return Base<T>::nearest(data);
    }
    void nearestK(const T &data, std::size_t k, std::vector<T> &nbh) const override {
        if (counter) ++*counter;
        Scope sc(NearestNeighbour);
        Base<T>::nearestK(data, k, nbh);
    }
    void nearestR(const T &data, double radius, std::vector<T> &nbh) const override {
        if (counter) ++*counter;
        Scope sc(NearestNeighbour);
        Base<T>::nearestR(data, radius, nbh);
    }
};
template <typename T>
using TimedGNAT = TimedNN<T, ompl::NearestNeighborsGNATNoThreadSafety>;
template <typename T>
using TimedLinear = TimedNN<T, ompl::NearestNeighborsLinear>;

}  // namespace prof
}  // namespace plan
